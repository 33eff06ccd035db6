//! The plots' drawing as numbers: from a move's planned curves (and what the drives reported) to SVG
//! coordinates, labels and marks. Pure functions, tested here; the components only draw what they return.

use cablebot_shared::motion_curves::{MoveCurves, Reversal};
use cablebot_shared::{coil_name, PerCable};

/// The drawing's size in its own units (the SVG scales to the block's width: about one unit a pixel on a phone).
pub const WIDTH: f64 = 320.0;
pub const HEIGHT: f64 = 140.0;
/// Room for the value labels on the left, the cable names on the right and the time below.
const LEFT: f64 = 46.0;
const RIGHT: f64 = 18.0;
const TOP: f64 = 10.0;
const BOTTOM: f64 = 20.0;
/// Cable names at the right end of their lines are kept at least this far apart.
const LABEL_GAP: f64 = 11.0;

/// What the drives reported at one instant, on the move's clock (s since it started).
#[derive(Debug, Clone, PartialEq)]
pub struct Measured {
    pub t_s: f64,
    /// Cable lengths (m), `None` where unknown.
    pub lengths_m: Vec<Option<f64>>,
    /// Motor speeds (counts/s) since the previous report, `None` for the first.
    pub speeds_counts_s: Vec<Option<f64>>,
    /// The middle of the interval those speeds were taken over (s).
    pub speeds_t_s: f64,
    /// The statics' tensions at the measured position (N).
    pub tensions_n: Vec<Option<f64>>,
}

/// One cable's line: its `points` attribute, how many points, and where its name goes.
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    pub cable: usize,
    pub points: String,
    pub count: usize,
    /// The name's place at the line's right end (nudged apart from the others' names).
    pub label: Option<(f64, f64)>,
}

/// A horizontal line across the plot (a limit, the slack, zero).
#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    pub y: f64,
    pub label: String,
    pub class: &'static str,
}

/// A vertical mark at an instant (a reversal, a braked or frozen line), with a dot on a curve if it has one.
#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    pub x: f64,
    pub dot_y: Option<f64>,
    pub label: String,
    pub class: &'static str,
}

/// Everything one plot draws.
#[derive(Debug, Clone, PartialEq)]
pub struct Plot {
    pub planned: Vec<Line>,
    pub measured: Vec<Line>,
    pub rules: Vec<Rule>,
    pub marks: Vec<Mark>,
    /// The values at the top and the bottom of the plot, as written there.
    pub top_label: String,
    pub bottom_label: String,
    /// The time at the right end, as written there (`6.2 s`).
    pub end_label: String,
    /// A limit beyond the top of the plot, said at the top instead of squashing the curves under it.
    pub above: Option<String>,
}

/// Time and value to drawing units.
#[derive(Debug, Clone, Copy)]
struct Frame {
    t_max: f64,
    lo: f64,
    hi: f64,
}

impl Frame {
    fn new(t_max: f64, lo: f64, hi: f64) -> Self {
        let (lo, hi) = if hi - lo > 1e-12 {
            (lo, hi)
        } else {
            (lo - 1.0, hi + 1.0)
        };
        Self {
            t_max: if t_max > 0.0 { t_max } else { 1.0 },
            lo,
            hi,
        }
    }

    fn x(&self, t: f64) -> f64 {
        LEFT + (t / self.t_max).clamp(0.0, 1.0) * (WIDTH - LEFT - RIGHT)
    }

    fn y(&self, v: f64) -> f64 {
        TOP + (self.hi - v) / (self.hi - self.lo) * (HEIGHT - TOP - BOTTOM)
    }
}

/// The lowest and highest value, padded by 8 % of the span (at least `least_span` wide).
fn padded(values: impl Iterator<Item = f64>, least_span: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return (-least_span / 2.0, least_span / 2.0);
    }
    let span = (hi - lo).max(least_span);
    let middle = (lo + hi) / 2.0;
    (middle - span * 0.54, middle + span * 0.54)
}

/// One line per cable through `(t, values)`, a value `None` left out; the names at the right ends kept apart.
fn lines(frame: &Frame, cables: usize, rows: &[(f64, Vec<Option<f64>>)]) -> Vec<Line> {
    let mut out: Vec<Line> = (0..cables)
        .map(|cable| {
            let points: Vec<(f64, f64)> = rows
                .iter()
                .filter_map(|(t, values)| {
                    let v = values.get(cable).copied().flatten()?;
                    v.is_finite().then(|| (frame.x(*t), frame.y(v)))
                })
                .collect();
            Line {
                cable,
                points: points
                    .iter()
                    .map(|(x, y)| format!("{x:.1},{y:.1}"))
                    .collect::<Vec<_>>()
                    .join(" "),
                count: points.len(),
                label: points.last().map(|&(x, y)| (x + 3.0, y + 4.0)),
            }
        })
        .collect();
    spread_labels(&mut out);
    out
}

/// Moves the names at the lines' ends apart (top to bottom, keeping their order), so two cables that end
/// at the same value (a symmetric move) stay readable.
fn spread_labels(lines: &mut [Line]) {
    let mut order: Vec<usize> = (0..lines.len()).filter(|&k| lines[k].label.is_some()).collect();
    order.sort_by(|&a, &b| {
        let (ya, yb) = (lines[a].label.map_or(0.0, |l| l.1), lines[b].label.map_or(0.0, |l| l.1));
        ya.total_cmp(&yb).then(a.cmp(&b))
    });
    let mut last = f64::NEG_INFINITY;
    for k in order {
        if let Some((x, y)) = lines[k].label {
            let y = y.max(last + LABEL_GAP);
            lines[k].label = Some((WIDTH - RIGHT + 3.0, y));
            let _ = x;
            last = y;
        }
    }
}

fn rows(
    curves: &MoveCurves,
    value: impl Fn(usize, &cablebot_shared::motion_curves::CurveSample) -> f64,
) -> Vec<(f64, Vec<Option<f64>>)> {
    curves
        .samples
        .iter()
        .map(|s| (s.t_s, (0..s.lengths_m.len()).map(|i| Some(value(i, s))).collect()))
        .collect()
}

fn measured_rows(
    measured: &[Measured],
    time: impl Fn(&Measured) -> f64,
    value: impl Fn(&Measured, usize) -> Option<f64>,
    cables: usize,
) -> Vec<(f64, Vec<Option<f64>>)> {
    measured
        .iter()
        .map(|m| (time(m), (0..cables).map(|i| value(m, i)).collect()))
        .collect()
}

fn all_values<'a>(rows: &'a [(f64, Vec<Option<f64>>)]) -> impl Iterator<Item = f64> + 'a {
    rows.iter().flat_map(|(_, values)| values.iter().filter_map(|v| *v))
}

/// `6.2 s`
pub fn seconds(t: f64) -> String {
    format!("{t:.1} s")
}

fn reversal_marks(frame: &Frame, reversals: &[Reversal], dot: impl Fn(&Reversal) -> f64) -> Vec<Mark> {
    reversals
        .iter()
        .map(|r| Mark {
            x: frame.x(r.t_s),
            dot_y: Some(frame.y(dot(r))),
            label: coil_name(r.cable).to_string(),
            class: "reversal",
        })
        .collect()
}

/// Each cable's length, as its change since the start of the move (cm): the cables' lengths differ by far more
/// than a move changes them, so on one scale their curves would be flat.
pub fn lengths(curves: &MoveCurves, measured: &[Measured]) -> Plot {
    let Some(first) = curves.samples.first() else {
        return empty();
    };
    let start: PerCable<f64> = first.lengths_m;
    let cables = start.len();
    let planned = rows(curves, |i, s| (s.lengths_m[i] - start[i]) * 100.0);
    let got = measured_rows(
        measured,
        |m| m.t_s,
        |m, i| m.lengths_m.get(i).copied().flatten().map(|l| (l - start[i]) * 100.0),
        cables,
    );
    let (lo, hi) = padded(all_values(&planned).chain(all_values(&got)).chain([0.0]), 0.2);
    let frame = Frame::new(curves.summary.duration_s, lo, hi);
    Plot {
        marks: reversal_marks(&frame, &curves.summary.reversals, |r| {
            (r.length_m - start[r.cable]) * 100.0
        }),
        planned: lines(&frame, cables, &planned),
        measured: lines(&frame, cables, &got),
        rules: vec![Rule {
            y: frame.y(0.0),
            label: String::new(),
            class: "zero",
        }],
        top_label: format!("{:+.1}", frame.hi),
        bottom_label: format!("{:+.1}", frame.lo),
        end_label: seconds(curves.summary.duration_s),
        above: None,
    }
}

/// Each motor's speed (counts/s), its limit above and below zero.
pub fn speeds(curves: &MoveCurves, measured: &[Measured], limit_word: &str) -> Plot {
    let Some(first) = curves.samples.first() else {
        return empty();
    };
    let cables = first.lengths_m.len();
    let planned = rows(curves, |i, s| s.motor_speeds_counts_s[i]);
    let got = measured_rows(
        measured,
        |m| m.speeds_t_s,
        |m, i| m.speeds_counts_s.get(i).copied().flatten(),
        cables,
    );
    let limit = curves
        .speed_limits_counts_s
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let fastest = all_values(&planned)
        .chain(all_values(&got))
        .map(f64::abs)
        .fold(0.0, f64::max);
    let reach = limit.max(fastest).max(1.0) * 1.1;
    let frame = Frame::new(curves.summary.duration_s, -reach, reach);
    let mut rules = vec![Rule {
        y: frame.y(0.0),
        label: String::new(),
        class: "zero",
    }];
    if limit.is_finite() {
        rules.push(Rule {
            y: frame.y(limit),
            label: format!("{limit_word} {limit:.0}"),
            class: "limit",
        });
        rules.push(Rule {
            y: frame.y(-limit),
            label: format!("−{limit:.0}"),
            class: "limit",
        });
    }
    Plot {
        marks: reversal_marks(&frame, &curves.summary.reversals, |_| 0.0),
        planned: lines(&frame, cables, &planned),
        measured: lines(&frame, cables, &got),
        rules,
        top_label: format!("{:.0}", frame.hi),
        bottom_label: format!("{:.0}", frame.lo),
        end_label: seconds(curves.summary.duration_s),
        above: None,
    }
}

/// Each cable's tension (N), from zero; the slack threshold drawn, and the tension limit drawn when it is
/// within reach of the curves (said at the top otherwise: 10 N over curves of 1–2 N would flatten them).
pub fn tensions(curves: &MoveCurves, measured: &[Measured], slack: (f64, &str), limit: (f64, &str)) -> Plot {
    let Some(first) = curves.samples.first() else {
        return empty();
    };
    let cables = first.lengths_m.len();
    let planned = rows(curves, |i, s| s.tensions_n[i]);
    let got = measured_rows(
        measured,
        |m| m.t_s,
        |m, i| m.tensions_n.get(i).copied().flatten(),
        cables,
    );
    let most = all_values(&planned).chain(all_values(&got)).fold(0.0, f64::max);
    let (min_n, slack_word) = slack;
    let (max_n, limit_word) = limit;
    let limit_in_reach = max_n <= most * 1.6;
    let hi = if limit_in_reach {
        max_n * 1.05
    } else {
        (most * 1.2).max(min_n * 2.0).max(0.5)
    };
    let frame = Frame::new(curves.summary.duration_s, 0.0, hi);
    let mut rules = vec![Rule {
        y: frame.y(min_n),
        label: slack_word.to_string(),
        class: "slack",
    }];
    if limit_in_reach {
        rules.push(Rule {
            y: frame.y(max_n),
            label: format!("{limit_word} {max_n:.0} N"),
            class: "limit",
        });
    }
    Plot {
        marks: Vec::new(),
        planned: lines(&frame, cables, &planned),
        measured: lines(&frame, cables, &got),
        rules,
        top_label: format!("{:.1}", frame.hi),
        bottom_label: "0".into(),
        end_label: seconds(curves.summary.duration_s),
        above: (!limit_in_reach).then(|| format!("↑ {limit_word} {max_n:.0} N")),
    }
}

/// An instant on a dry run's timeline worth marking: a braked or a frozen line.
#[derive(Debug, Clone, PartialEq)]
pub struct TimelineMark {
    pub t_s: f64,
    pub label: String,
    pub class: &'static str,
}

/// The cable lengths over a dry run's timeline (their change since its start, cm), the braked and frozen
/// instants marked.
pub fn timeline(duration_s: f64, rows_m: &[(f64, Option<PerCable<f64>>)], marks: &[TimelineMark]) -> Plot {
    let Some(start) = rows_m.iter().find_map(|(_, l)| *l) else {
        return empty();
    };
    let cables = start.len();
    let changes: Vec<(f64, Vec<Option<f64>>)> = rows_m
        .iter()
        .map(|(t, l)| (*t, (0..cables).map(|i| l.map(|l| (l[i] - start[i]) * 100.0)).collect()))
        .collect();
    let (lo, hi) = padded(all_values(&changes).chain([0.0]), 0.2);
    let frame = Frame::new(duration_s, lo, hi);
    Plot {
        planned: lines(&frame, cables, &changes),
        measured: Vec::new(),
        rules: vec![Rule {
            y: frame.y(0.0),
            label: String::new(),
            class: "zero",
        }],
        marks: marks
            .iter()
            .map(|m| Mark {
                x: frame.x(m.t_s),
                dot_y: None,
                label: m.label.clone(),
                class: m.class,
            })
            .collect(),
        top_label: format!("{:+.1}", frame.hi),
        bottom_label: format!("{:+.1}", frame.lo),
        end_label: seconds(duration_s),
        above: None,
    }
}

fn empty() -> Plot {
    Plot {
        planned: Vec::new(),
        measured: Vec::new(),
        rules: Vec::new(),
        marks: Vec::new(),
        top_label: String::new(),
        bottom_label: String::new(),
        end_label: String::new(),
        above: None,
    }
}

/// Where the plot area lies, for the view's axes: left, top, right, bottom.
pub const AREA: (f64, f64, f64, f64) = (LEFT, TOP, WIDTH - RIGHT, HEIGHT - BOTTOM);

#[cfg(test)]
mod tests {
    use super::*;
    use cablebot_shared::motion_curves::move_curves;
    use cablebot_shared::{MotionLimits, SuspendedConfig, SuspendedDesign, Vec3};

    fn curves() -> MoveCurves {
        let d = SuspendedDesign::new(SuspendedConfig::default()).unwrap();
        move_curves(
            &d,
            &Vec3::new(1.0, 1.0, 1.0),
            &Vec3::new(2.0, 2.0, 1.0),
            &MotionLimits::default(),
        )
        .unwrap()
    }

    fn points(line: &str) -> Vec<(f64, f64)> {
        line.split(' ')
            .map(|pair| {
                let (x, y) = pair.split_once(',').unwrap();
                (x.parse().unwrap(), y.parse().unwrap())
            })
            .collect()
    }

    #[test]
    fn every_sample_is_a_point_from_the_left_edge_to_the_right_one() {
        let c = curves();
        let plot = lengths(&c, &[]);
        assert_eq!(plot.planned.len(), 4);
        for line in &plot.planned {
            assert_eq!(line.count, c.samples.len());
            let p = points(&line.points);
            assert_eq!(p.len(), c.samples.len());
            assert_eq!(p[0].0, LEFT);
            assert_eq!(p.last().unwrap().0, WIDTH - RIGHT);
            // Every point inside the drawing.
            assert!(
                p.iter().all(|(_, y)| *y >= TOP - 0.05 && *y <= HEIGHT - BOTTOM + 0.05),
                "{p:?}"
            );
        }
        // Each line starts at zero change.
        let zero = plot.rules[0].y;
        assert!(plot
            .planned
            .iter()
            .all(|l| (points(&l.points)[0].1 - zero).abs() < 0.06));
        assert!(plot.measured.iter().all(|l| l.count == 0));
        // B and D reverse: a mark each, at the same instant (half-way), the dot on the curve's lowest point.
        assert_eq!(plot.marks.len(), 2);
        let mid = (LEFT + WIDTH - RIGHT) / 2.0;
        for mark in &plot.marks {
            assert!((mark.x - mid).abs() < 0.5, "{mark:?}");
            let lowest = points(&plot.planned[if mark.label == "B" { 1 } else { 3 }].points)
                .iter()
                .map(|p| p.1)
                .fold(f64::MIN, f64::max);
            assert!((mark.dot_y.unwrap() - lowest).abs() < 0.2, "{mark:?} {lowest}");
        }
        // B and D end at the same value: their names are moved apart.
        let (b, d) = (plot.planned[1].label.unwrap(), plot.planned[3].label.unwrap());
        assert!((b.1 - d.1).abs() >= LABEL_GAP - 1e-9, "{b:?} {d:?}");
    }

    #[test]
    fn the_speed_limit_is_drawn_above_and_below_zero_and_contains_every_speed() {
        let c = curves();
        let plot = speeds(&c, &[], "limit");
        let limits: Vec<&Rule> = plot.rules.iter().filter(|r| r.class == "limit").collect();
        assert_eq!(limits.len(), 2);
        let zero = plot.rules[0].y;
        assert!((limits[0].y + limits[1].y) / 2.0 - zero < 1e-9);
        for line in &plot.planned {
            for (_, y) in points(&line.points) {
                assert!(y >= limits[0].y - 0.06 && y <= limits[1].y + 0.06);
            }
        }
        assert!(limits[0].label.starts_with("limit "));
    }

    #[test]
    fn a_far_tension_limit_is_said_at_the_top_and_a_near_one_drawn() {
        let c = curves();
        let far = tensions(&c, &[], (0.17, "slack"), (10.0, "limit"));
        assert_eq!(far.rules.len(), 1);
        assert_eq!(far.above.as_deref(), Some("↑ limit 10 N"));
        let near = tensions(&c, &[], (0.17, "slack"), (2.0, "limit"));
        assert_eq!(near.rules.len(), 2);
        assert!(near.above.is_none());
        assert!(near.rules[1].y < near.rules[0].y);
    }

    #[test]
    fn what_the_drives_reported_is_drawn_where_it_was_reported() {
        let c = curves();
        let l0 = c.samples[0].lengths_m;
        let report = |t: f64, dl: f64| Measured {
            t_s: t,
            lengths_m: (0..4).map(|i| Some(l0[i] + dl)).collect(),
            speeds_counts_s: vec![None; 4],
            speeds_t_s: t,
            tensions_n: vec![None, Some(1.0), None, None],
        };
        let measured = [report(0.0, 0.0), report(c.summary.duration_s / 2.0, 0.01)];
        let plot = lengths(&c, &measured);
        assert_eq!(plot.measured[0].count, 2);
        let p = points(&plot.measured[0].points);
        assert!((p[1].0 - (LEFT + WIDTH - RIGHT) / 2.0).abs() < 0.06);
        assert!(p[1].1 < p[0].1, "1 cm longer is higher up: {p:?}");
        let t = tensions(&c, &measured, (0.17, "slack"), (10.0, "limit"));
        assert_eq!(t.measured[1].count, 2);
        assert_eq!(t.measured[0].count, 0);
    }
}
