//! The plot of the platform phone's block: the acceleration measured along the phone's x, y and z over the last
//! seconds, the bump threshold as a line above and below zero, each bump a mark. Drawn as SVG by the app (no
//! chart library): the geometry is a pure function of the samples, tested here; the view only draws it.

use crate::wire::{PlatformBump, PlatformSample};
use cablebot_shared::sensors::Axes;
use leptos::prelude::*;

/// How much the plot shows (ms).
pub const WINDOW_MS: f64 = 10_000.0;
/// The drawing's size in its own units (the SVG scales to the block's width).
pub const WIDTH: f64 = 600.0;
pub const HEIGHT: f64 = 200.0;
/// More points than pixels only costs time: a line is thinned to at most this many.
const MAX_POINTS: usize = 600;

/// What the SVG draws, in drawing units: x from the window's start (0) to now (`WIDTH`), y down from the top.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotGeometry {
    /// One polyline's `points` per axis (x, y, z).
    pub lines: [String; 3],
    /// The plot's half range (m/s²): the top is +`y_max`, the bottom −`y_max`.
    pub y_max: f64,
    /// Where +threshold and −threshold lie.
    pub threshold_y: [f64; 2],
    /// Where zero lies.
    pub zero_y: f64,
    /// Each bump in the window: its x, and whether it stopped a motion.
    pub bumps: Vec<(f64, bool)>,
}

/// The acceleration without gravity of each sample, phone frame: the phone's own when it gives one, otherwise
/// the raw reading less its mean over the samples shown (gravity, as the phone lies still on average).
pub fn dynamic(samples: &[PlatformSample]) -> Vec<(f64, Axes)> {
    let count = samples.len().max(1) as f64;
    let mean = samples.iter().fold(Axes::default(), |sum, s| {
        let a = s.acceleration_including_gravity;
        Axes::new(sum.x + a.x / count, sum.y + a.y / count, sum.z + a.z / count)
    });
    samples
        .iter()
        .map(|s| {
            let a = s.acceleration.unwrap_or_else(|| {
                let g = s.acceleration_including_gravity;
                Axes::new(g.x - mean.x, g.y - mean.y, g.z - mean.z)
            });
            (s.at_ms, a)
        })
        .collect()
}

/// The plot of `samples` and `bumps` in the window that ends at `now_ms` (server clock), with the bump
/// `threshold` (m/s²).
pub fn geometry(samples: &[PlatformSample], bumps: &[PlatformBump], now_ms: f64, threshold: f64) -> PlotGeometry {
    let start = now_ms - WINDOW_MS;
    let shown: Vec<PlatformSample> = samples
        .iter()
        .filter(|s| s.at_ms >= start && s.at_ms <= now_ms)
        .copied()
        .collect();
    let values = dynamic(&shown);
    let largest = values
        .iter()
        .flat_map(|(_, a)| [a.x, a.y, a.z])
        .filter(|v| v.is_finite())
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    // The threshold always shows, with room above it; a knock beyond it widens the plot.
    let y_max = (threshold * 1.5).max(largest * 1.1).max(0.5);
    let x_of = |at_ms: f64| (at_ms - start) / WINDOW_MS * WIDTH;
    let y_of = |value: f64| HEIGHT / 2.0 - value / y_max * (HEIGHT / 2.0);
    let step = values.len().div_ceil(MAX_POINTS).max(1);
    let line = |axis: fn(&Axes) -> f64| {
        let mut points = String::new();
        for (at_ms, a) in values.iter().step_by(step) {
            if !points.is_empty() {
                points.push(' ');
            }
            points.push_str(&format!("{:.1},{:.1}", x_of(*at_ms), y_of(axis(a))));
        }
        points
    };
    PlotGeometry {
        lines: [line(|a| a.x), line(|a| a.y), line(|a| a.z)],
        y_max,
        threshold_y: [y_of(threshold), y_of(-threshold)],
        zero_y: y_of(0.0),
        bumps: bumps
            .iter()
            .filter(|b| b.at_ms >= start && b.at_ms <= now_ms)
            .map(|b| (x_of(b.at_ms), b.stopped_motion))
            .collect(),
    }
}

/// The drawing. `label` names it for a screen reader (and says what it shows).
#[component]
pub fn PlatformPlot(
    geometry: Memo<PlotGeometry>,
    label: Signal<String>,
    threshold_word: Signal<String>,
    bump_word: Signal<String>,
) -> impl IntoView {
    let line = move |i: usize| move || geometry.with(|g| g.lines[i].clone());
    let bumps = move || {
        geometry.with(|g| {
            g.bumps
                .iter()
                .map(|&(x, stopped)| {
                    view! {
                        <g class="plot-bump" class:stopped=stopped>
                            <line x1=x x2=x y1=0 y2=HEIGHT />
                            <text x=x + 3.0 y=14>{move || bump_word.get()}</text>
                        </g>
                    }
                })
                .collect_view()
        })
    };
    let scale = move || geometry.with(|g| format!("±{:.1}", g.y_max));
    view! {
        <figure class="platform-plot" id="platform-plot">
            <svg viewBox=format!("0 0 {WIDTH} {HEIGHT}") role="img" aria-label=move || label.get()>
                <title>{move || label.get()}</title>
                <line class="plot-zero" x1=0 x2=WIDTH y1=move || geometry.with(|g| g.zero_y) y2=move || geometry.with(|g| g.zero_y) />
                <line class="plot-threshold" x1=0 x2=WIDTH y1=move || geometry.with(|g| g.threshold_y[0]) y2=move || geometry.with(|g| g.threshold_y[0]) />
                <line class="plot-threshold" x1=0 x2=WIDTH y1=move || geometry.with(|g| g.threshold_y[1]) y2=move || geometry.with(|g| g.threshold_y[1]) />
                {bumps}
                <polyline class="plot-line axis-x" data-axis="x" points=line(0) />
                <polyline class="plot-line axis-y" data-axis="y" points=line(1) />
                <polyline class="plot-line axis-z" data-axis="z" points=line(2) />
                <text class="plot-scale" x=4 y=HEIGHT - 6.0>{scale}</text>
            </svg>
            <figcaption class="plot-legend">
                <span class="axis-x">"x"</span>
                <span class="axis-y">"y"</span>
                <span class="axis-z">"z"</span>
                <span class="plot-threshold-key">{move || threshold_word.get()}</span>
            </figcaption>
        </figure>
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(at_ms: f64, x: f64) -> PlatformSample {
        PlatformSample {
            at_ms,
            t_ms: at_ms,
            acceleration_including_gravity: Axes::new(x, 0.0, 9.81),
            acceleration: Some(Axes::new(x, 0.0, 0.0)),
        }
    }

    fn points(line: &str) -> Vec<(f64, f64)> {
        line.split(' ')
            .map(|pair| {
                let (x, y) = pair.split_once(',').expect("x,y");
                (x.parse().expect("x"), y.parse().expect("y"))
            })
            .collect()
    }

    #[test]
    fn time_runs_left_to_right_over_the_window_and_the_threshold_lines_lie_at_its_values() {
        let now = 50_000.0;
        let samples = [
            sample(now - 20_000.0, 1.0),
            sample(now - WINDOW_MS, 0.0),
            sample(now - 5_000.0, 3.0),
            sample(now, -3.0),
        ];
        let g = geometry(&samples, &[], now, 3.0);
        let x = points(&g.lines[0]);
        // The sample older than the window is left out; the others from the left edge to the right one.
        assert_eq!(x.len(), 3);
        assert_eq!((x[0].0, x[1].0, x[2].0), (0.0, WIDTH / 2.0, WIDTH));
        assert_eq!(g.y_max, 4.5);
        assert_eq!(g.zero_y, HEIGHT / 2.0);
        assert_eq!(x[0].1, g.zero_y);
        // +3 m/s² is on the upper threshold line, −3 on the lower one.
        assert!((x[1].1 - g.threshold_y[0]).abs() < 0.06, "{x:?} {g:?}");
        assert!((x[2].1 - g.threshold_y[1]).abs() < 0.06, "{x:?} {g:?}");
        assert!(g.threshold_y[0] < g.zero_y && g.zero_y < g.threshold_y[1]);
    }

    #[test]
    fn a_knock_beyond_the_threshold_widens_the_plot_and_each_bump_in_the_window_is_marked() {
        let now = 10_000.0;
        let bump = |at_ms, stopped_motion| PlatformBump {
            at_ms,
            magnitude_m_s2: 9.0,
            peak_m_s2: None,
            stopped_motion,
            stop_ms: None,
        };
        let g = geometry(
            &[sample(9_000.0, 10.0)],
            &[bump(-1.0, false), bump(7_500.0, true)],
            now,
            3.0,
        );
        assert!((g.y_max - 11.0).abs() < 1e-9, "{}", g.y_max);
        assert_eq!(g.bumps, vec![(WIDTH * 0.75, true)]);
        assert!(points(&g.lines[0])[0].1 >= 0.0);
    }

    #[test]
    fn without_the_phones_own_gravity_free_reading_the_mean_reading_stands_for_gravity() {
        let mut a = sample(1.0, 0.0);
        let mut b = sample(2.0, 0.0);
        a.acceleration = None;
        b.acceleration = None;
        a.acceleration_including_gravity = Axes::new(1.0, 0.0, 9.0);
        b.acceleration_including_gravity = Axes::new(-1.0, 0.0, 11.0);
        let values = dynamic(&[a, b]);
        assert_eq!(values[0], (1.0, Axes::new(1.0, 0.0, -1.0)));
        assert_eq!(values[1], (2.0, Axes::new(-1.0, 0.0, 1.0)));
    }

    #[test]
    fn a_long_window_is_thinned_and_an_empty_one_draws_nothing() {
        let now = WINDOW_MS;
        let many: Vec<PlatformSample> = (0..2500).map(|i| sample(i as f64 * 4.0, 0.0)).collect();
        let g = geometry(&many, &[], now, 3.0);
        assert!(points(&g.lines[1]).len() <= MAX_POINTS);
        assert!(geometry(&[], &[], now, 3.0).lines.iter().all(String::is_empty));
    }
}
