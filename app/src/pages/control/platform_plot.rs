//! The plot of the platform phone's block: the acceleration measured along x, y and z over the last seconds
//! (the phone's axes, or the robot's once the phone is aligned), drawn over the planner's commanded
//! acceleration (the trapezoid's steps: per axis once aligned, else only its size, since the phone's axes are
//! not the robot's), the bump threshold as a line above and below zero, each bump a mark. Drawn as SVG by the
//! app (no chart library): the geometry is a pure function of the samples, tested here; the view only draws it.

use crate::wire::{PlatformBump, PlatformCommandedLine, PlatformSample};
use cablebot_shared::sensors::Axes;
use cablebot_shared::Vec3;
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
    /// The commanded acceleration's polylines: one per robot axis when `per_axis`, else one, its size.
    pub commanded: Vec<String>,
    /// The samples are in the robot's axes, so the commanded acceleration is drawn axis by axis.
    pub per_axis: bool,
}

/// The commanded acceleration over the window as a step line: `value` of each step's vector, zero between
/// steps and between lines, from the window's `start` to `now_ms`; times and values already placed by `x_of`
/// and `y_of`.
fn step_line(
    lines: &[PlatformCommandedLine],
    start: f64,
    now_ms: f64,
    value: impl Fn(&Vec3) -> f64,
    x_of: impl Fn(f64) -> f64,
    y_of: impl Fn(f64) -> f64,
) -> String {
    let mut steps: Vec<(f64, f64, f64)> = lines
        .iter()
        .flat_map(|line| {
            line.steps.iter().map(move |step| {
                (
                    line.start_at_ms + step.from_s * 1000.0,
                    line.start_at_ms + step.to_s * 1000.0,
                    step.accel_m_s2,
                )
            })
        })
        .filter(|(from, to, _)| *to > start && *from < now_ms)
        .map(|(from, to, a)| (from.max(start), to.min(now_ms), value(&a)))
        .collect();
    steps.sort_by(|a, b| a.0.total_cmp(&b.0));
    let zero = y_of(0.0);
    let mut points = vec![(x_of(start), zero)];
    for (from, to, v) in steps {
        let y = y_of(v);
        points.extend([(x_of(from), zero), (x_of(from), y), (x_of(to), y), (x_of(to), zero)]);
    }
    points.push((x_of(now_ms), zero));
    points
        .iter()
        .map(|(x, y)| format!("{x:.1},{y:.1}"))
        .collect::<Vec<_>>()
        .join(" ")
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

/// The plot of `samples`, `bumps` and the `commanded` lines in the window that ends at `now_ms` (server clock),
/// with the bump `threshold` (m/s²); `per_axis`: the samples are in the robot's axes.
pub fn geometry(
    samples: &[PlatformSample],
    bumps: &[PlatformBump],
    commanded: &[PlatformCommandedLine],
    per_axis: bool,
    now_ms: f64,
    threshold: f64,
) -> PlotGeometry {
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
    let commanded = if per_axis {
        vec![
            step_line(commanded, start, now_ms, |a| a.x, x_of, y_of),
            step_line(commanded, start, now_ms, |a| a.y, x_of, y_of),
            step_line(commanded, start, now_ms, |a| a.z, x_of, y_of),
        ]
    } else {
        vec![step_line(commanded, start, now_ms, |a| a.norm(), x_of, y_of)]
    };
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
        commanded,
        per_axis,
    }
}

/// The drawing. `label` names it for a screen reader (and says what it shows).
#[component]
pub fn PlatformPlot(
    geometry: Memo<PlotGeometry>,
    label: Signal<String>,
    threshold_word: Signal<String>,
    bump_word: Signal<String>,
    commanded_word: Signal<String>,
    /// Said under the plot while the samples are in the phone's axes.
    align_note: Signal<String>,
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
    const AXES: [&str; 3] = ["x", "y", "z"];
    let commanded = move || {
        geometry.with(|g| {
            g.commanded
                .iter()
                .enumerate()
                .map(|(i, points)| {
                    // Per axis, in that axis's colour; its size alone, in the commanded colour.
                    let axis = if g.per_axis { AXES[i] } else { "size" };
                    view! {
                        <polyline class=format!("plot-commanded axis-{axis}") data-commanded=axis points=points.clone() />
                    }
                })
                .collect_view()
        })
    };
    let per_axis = move || geometry.with(|g| g.per_axis);
    view! {
        <figure class="platform-plot" id="platform-plot">
            <svg viewBox=format!("0 0 {WIDTH} {HEIGHT}") role="img" aria-label=move || label.get()>
                <title>{move || label.get()}</title>
                <line class="plot-zero" x1=0 x2=WIDTH y1=move || geometry.with(|g| g.zero_y) y2=move || geometry.with(|g| g.zero_y) />
                <line class="plot-threshold" x1=0 x2=WIDTH y1=move || geometry.with(|g| g.threshold_y[0]) y2=move || geometry.with(|g| g.threshold_y[0]) />
                <line class="plot-threshold" x1=0 x2=WIDTH y1=move || geometry.with(|g| g.threshold_y[1]) y2=move || geometry.with(|g| g.threshold_y[1]) />
                {bumps}
                {commanded}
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
                <span class="plot-commanded-key">{move || commanded_word.get()}</span>
            </figcaption>
            <Show when=move || !per_axis()>
                <p class="hint plot-align-note" id="platform-align-note">{move || align_note.get()}</p>
            </Show>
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
        let g = geometry(&samples, &[], &[], false, now, 3.0);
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
            &[],
            false,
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

    /// A move along x starting 4 s before now: 0.5 s at +0.2 m/s², 1 s of cruise, 0.5 s at −0.2 m/s².
    fn move_along_x(now: f64) -> PlatformCommandedLine {
        let step = |from_s, to_s, a| cablebot_shared::sensors::AccelStep {
            from_s,
            to_s,
            accel_m_s2: Vec3::new(a, 0.0, 0.0),
        };
        PlatformCommandedLine {
            start_at_ms: now - 4_000.0,
            steps: vec![step(0.0, 0.5, 0.2), step(1.5, 2.0, -0.2)],
        }
    }

    #[test]
    fn aligned_the_commanded_steps_are_drawn_per_axis_where_and_when_they_were_commanded() {
        let now = 20_000.0;
        let g = geometry(&[sample(now - 1.0, 0.0)], &[], &[move_along_x(now)], true, now, 3.0);
        assert!(g.per_axis);
        assert_eq!(g.commanded.len(), 3);
        let x = points(&g.commanded[0]);
        let at = |ms_before_now: f64| WIDTH - ms_before_now / WINDOW_MS * WIDTH;
        let y_of = |value: f64| HEIGHT / 2.0 - value / g.y_max * (HEIGHT / 2.0);
        // Zero from the window's start, up to +0.2 at the move's start for 0.5 s, down to −0.2 for its braking,
        // zero again until now.
        let want = [
            (0.0, g.zero_y),
            (at(4_000.0), g.zero_y),
            (at(4_000.0), y_of(0.2)),
            (at(3_500.0), y_of(0.2)),
            (at(3_500.0), g.zero_y),
            (at(2_500.0), g.zero_y),
            (at(2_500.0), y_of(-0.2)),
            (at(2_000.0), y_of(-0.2)),
            (at(2_000.0), g.zero_y),
            (WIDTH, g.zero_y),
        ];
        assert_eq!(x.len(), want.len(), "{x:?}");
        for (got, want) in x.iter().zip(want) {
            assert!(
                (got.0 - want.0).abs() < 0.06 && (got.1 - want.1).abs() < 0.06,
                "{got:?} vs {want:?}"
            );
        }
        // Nothing along y and z: flat at zero.
        assert!(points(&g.commanded[1]).iter().all(|p| p.1 == g.zero_y));
        assert!(points(&g.commanded[2]).iter().all(|p| p.1 == g.zero_y));
    }

    #[test]
    fn not_aligned_only_the_commanded_size_is_drawn_and_a_step_outside_the_window_is_left_out() {
        let now = 20_000.0;
        let mut old = move_along_x(now);
        old.start_at_ms = now - 30_000.0;
        let g = geometry(&[], &[], &[move_along_x(now), old], false, now, 3.0);
        assert!(!g.per_axis);
        assert_eq!(g.commanded.len(), 1);
        let size = points(&g.commanded[0]);
        // Both steps upwards (a size is never negative), the old move nowhere.
        assert_eq!(size.len(), 10, "{size:?}");
        let top = HEIGHT / 2.0 - 0.2 / g.y_max * (HEIGHT / 2.0);
        assert_eq!(size.iter().filter(|p| (p.1 - top).abs() < 0.06).count(), 4, "{size:?}");
        assert!(size.iter().all(|p| p.1 <= g.zero_y));
        // A step cut by the window's left edge starts at the edge.
        let mut early = move_along_x(now);
        early.start_at_ms = now - WINDOW_MS - 250.0;
        let cut = points(&geometry(&[], &[], &[early], false, now, 3.0).commanded[0]);
        assert_eq!((cut[1].0, cut[2].0), (0.0, 0.0), "{cut:?}");
    }

    #[test]
    fn a_long_window_is_thinned_and_an_empty_one_draws_nothing() {
        let now = WINDOW_MS;
        let many: Vec<PlatformSample> = (0..2500).map(|i| sample(i as f64 * 4.0, 0.0)).collect();
        let g = geometry(&many, &[], &[], false, now, 3.0);
        assert!(points(&g.lines[1]).len() <= MAX_POINTS);
        assert!(geometry(&[], &[], &[], false, now, 3.0)
            .lines
            .iter()
            .all(String::is_empty));
    }
}
