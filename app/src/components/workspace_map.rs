//! The workspace map: where the platform may go with every cable taut, seen from above at a chosen height,
//! each cell coloured by the least cable tension or by the conditioning there. Computed in the browser with
//! the same workspace check and statics as the server.

use crate::format::fixed;
use crate::i18n::*;
use crate::live::use_live;
use crate::text::text;
use cablebot_shared::{RobotDesign, Vec3};
use leptos::prelude::*;

/// Cells along each side of the map.
pub const CELLS: usize = 30;
/// SVG units per metre, as in the picture.
const SCALE: f64 = 100.0;

/// What the cells show.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Measure {
    /// The least cable tension of the best equilibrium (N): low means close to going slack.
    MinTension,
    /// σ_min of the Jacobian: low means weak and imprecise.
    Conditioning,
}

/// One slice: the grid and each cell's value (`None` where the workspace check refuses the point).
#[derive(Debug, Clone, PartialEq)]
pub struct Slice {
    /// Lower-left corner and cell size, metres.
    pub x0: f64,
    pub y0: f64,
    pub cell_x: f64,
    pub cell_y: f64,
    /// Row by row from y0 upward, CELLS × CELLS.
    pub values: Vec<Option<f64>>,
    /// Smallest and largest value over the reachable cells.
    pub range: Option<(f64, f64)>,
    /// The coils seen from above, metres.
    pub coils: Vec<[f64; 2]>,
}

/// The slice at height `z` over the coils' footprint (the reachable area lies inside it).
pub fn slice(design: &dyn RobotDesign, z: f64, measure: Measure) -> Slice {
    let coils = design.coils();
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for c in coils {
        x0 = x0.min(c.x);
        y0 = y0.min(c.y);
        x1 = x1.max(c.x);
        y1 = y1.max(c.y);
    }
    if coils.is_empty() {
        (x0, y0, x1, y1) = (0.0, 0.0, 1.0, 1.0);
    }
    let (cell_x, cell_y) = ((x1 - x0) / CELLS as f64, (y1 - y0) / CELLS as f64);
    let mut values = Vec::with_capacity(CELLS * CELLS);
    for row in 0..CELLS {
        for col in 0..CELLS {
            let p = Vec3::new(x0 + (col as f64 + 0.5) * cell_x, y0 + (row as f64 + 0.5) * cell_y, z);
            values.push(design.check(&p).ok().and_then(|accepted| match measure {
                Measure::MinTension => accepted.statics.best_min_tension_n,
                Measure::Conditioning => Some(accepted.sigma_min),
            }));
        }
    }
    let range = values.iter().flatten().fold(None, |range: Option<(f64, f64)>, &v| {
        Some(range.map_or((v, v), |(lo, hi)| (lo.min(v), hi.max(v))))
    });
    Slice {
        x0,
        y0,
        cell_x,
        cell_y,
        values,
        range,
        coils: coils.iter().map(|c| [c.x, c.y]).collect(),
    }
}

/// Red (low) through yellow to green (high), for a value's place `t` (0 to 1) in the slice's range.
pub fn colour(t: f64) -> String {
    format!("hsl({:.0} 70% 45%)", 10.0 + 120.0 * t.clamp(0.0, 1.0))
}

#[component]
pub fn WorkspaceMap() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    // Heights the slider offers: the floor to just under the lowest coil.
    let bounds = Memo::new(move |_| {
        let limits = live.robot.with(|info| info.robot.limits);
        let top = live
            .robot
            .with(|info| info.robot.coils.iter().map(|c| c.z).fold(f64::MAX, f64::min))
            - limits.min_below_coils_m;
        (limits.floor_z_m, top.max(limits.floor_z_m + 0.01))
    });
    let start = live
        .state
        .with_untracked(|s| s.position.map(|p| p[2]))
        .unwrap_or_else(|| live.robot.with_untracked(|info| info.robot.home.z));
    let z = RwSignal::new((start * 100.0).round() / 100.0);
    let measure = RwSignal::new(Measure::MinTension);
    let map = Memo::new(move |_| {
        let design = live.design()?;
        Some(slice(&design, z.get(), measure.get()))
    });
    let platform = Memo::new(move |_| live.state.with(|s| s.position));
    let target = Memo::new(move |_| {
        live.state
            .with(|s| s.challenge.as_ref().map(|c| (c.target, c.radius_m)))
    });
    let measure_choice = move |m: Measure| {
        view! {
            <label class:selected=move || measure.get() == m>
                <input
                    type="radio"
                    name="workspace-measure"
                    value=match m {
                        Measure::MinTension => "tension",
                        Measure::Conditioning => "conditioning",
                    }
                    prop:checked=move || measure.get() == m
                    on:change=move |_| measure.set(m)
                />
                {move || match m {
                    Measure::MinTension => t_string!(i18n, workspace.tension),
                    Measure::Conditioning => t_string!(i18n, workspace.conditioning),
                }}
            </label>
        }
    };
    view! {
        <>
            <p class="help">{text(i18n, |l| td_string!(l, workspace.help))}</p>
            <div class="workspace-height">
                <label for="workspace-z">{text(i18n, |l| td_string!(l, workspace.height))}</label>
                <input
                    id="workspace-z"
                    type="range"
                    min=move || format!("{:.2}", bounds.get().0)
                    max=move || format!("{:.2}", bounds.get().1)
                    step="0.01"
                    prop:value=move || format!("{:.2}", z.get())
                    on:input=move |event| {
                        if let Ok(value) = event_target_value(&event).parse::<f64>() {
                            z.set(value)
                        }
                    }
                />
                <output id="workspace-z-value">{move || format!("{} m", fixed(z.get(), 2))}</output>
            </div>
            <div class="workspace-tools">
                <fieldset class="segmented" id="workspace-measure">
                    <legend class="visually-hidden">{text(i18n, |l| td_string!(l, workspace.colour_by))}</legend>
                    {measure_choice(Measure::MinTension)}
                    {measure_choice(Measure::Conditioning)}
                </fieldset>
                <button
                    type="button"
                    id="workspace-at-platform"
                    disabled=move || platform.get().is_none()
                    on:click=move |_| {
                        if let Some(p) = platform.get_untracked() {
                            let (lo, hi) = bounds.get_untracked();
                            z.set(((p[2] * 100.0).round() / 100.0).clamp(lo, hi));
                        }
                    }
                >
                    {text(i18n, |l| td_string!(l, workspace.at_platform))}
                </button>
            </div>
            {move || {
                map.get()
                    .map(|slice| {
                        let range = slice.range;
                        view! {
                            <MapView slice platform target />
                            <Legend measure=measure.get() range />
                        }
                    })
            }}
        </>
    }
}

#[component]
fn MapView(slice: Slice, platform: Memo<Option<[f64; 3]>>, target: Memo<Option<([f64; 3], f64)>>) -> impl IntoView {
    let i18n = use_i18n();
    let (w, h) = (slice.cell_x * SCALE, slice.cell_y * SCALE);
    let span = CELLS as f64;
    let view_box = format!(
        "{:.1} {:.1} {:.1} {:.1}",
        slice.x0 * SCALE - 5.0,
        -(slice.y0 + slice.cell_y * span) * SCALE - 5.0,
        w * span + 10.0,
        h * span + 10.0
    );
    let (lo, hi) = slice.range.unwrap_or((0.0, 1.0));
    let reachable = slice.values.iter().flatten().count();
    let cells = slice
        .values
        .iter()
        .enumerate()
        .map(|(i, value)| {
            let (row, col) = (i / CELLS, i % CELLS);
            let x = (slice.x0 + col as f64 * slice.cell_x) * SCALE;
            // SVG y grows downwards: the row's top edge is at −(y + cell) · scale.
            let y = -(slice.y0 + (row as f64 + 1.0) * slice.cell_y) * SCALE;
            let fill = match value {
                Some(v) if hi > lo => colour((v - lo) / (hi - lo)),
                Some(_) => colour(1.0),
                None => "#dde1e6".to_string(),
            };
            view! {
                <rect
                    class="cell"
                    class:out=value.is_none()
                    x=format!("{x:.1}")
                    y=format!("{y:.1}")
                    width=format!("{:.2}", w + 0.3)
                    height=format!("{:.2}", h + 0.3)
                    fill=fill
                />
            }
        })
        .collect_view();
    // The coils stand at the corners of the map: they say which way is which.
    let coils = slice
        .coils
        .iter()
        .enumerate()
        .map(|(i, &[x, y])| {
            let (cx, cy) = (x * SCALE, -y * SCALE);
            let label_x = if x > slice.x0 + span * slice.cell_x / 2.0 {
                cx - 14.0
            } else {
                cx + 4.0
            };
            let label_y = if y > slice.y0 + span * slice.cell_y / 2.0 {
                cy + 16.0
            } else {
                cy - 5.0
            };
            view! {
                <circle class="coil" cx=cx cy=cy r="4" />
                <text class="coil-label" x=label_x y=label_y>
                    {cablebot_shared::coil_name(i).to_string()}
                </text>
            }
        })
        .collect_view();
    let marker = move || {
        platform.get().map(|[x, y, _]| {
            view! { <circle class="platform" id="workspace-platform" cx=x * SCALE cy=-y * SCALE r="6" /> }
        })
    };
    let goal = move || {
        target.get().map(|([x, y, _], radius)| {
            view! {
                <circle class="goal" cx=x * SCALE cy=-y * SCALE r=(radius * SCALE).max(3.0) />
                <path
                    class="goal-cross"
                    d=format!(
                        "M{:.1} {:.1}h10m-5 -5v10",
                        x * SCALE - 5.0,
                        -y * SCALE,
                    )
                />
            }
        })
    };
    view! {
        <svg
            class="workspace-map"
            id="workspace-map"
            viewBox=view_box
            role="img"
            data-reachable=reachable
            aria-label=move || t_string!(i18n, workspace.title)
        >
            <g class="cells">{cells}</g>
            {coils}
            {goal}
            {marker}
        </svg>
    }
}

#[component]
fn Legend(measure: Measure, range: Option<(f64, f64)>) -> impl IntoView {
    let i18n = use_i18n();
    let (unit, decimals) = match measure {
        Measure::MinTension => (" N", 2),
        Measure::Conditioning => ("", 2),
    };
    let label = move || match measure {
        Measure::MinTension => t_string!(i18n, workspace.legend_tension),
        Measure::Conditioning => t_string!(i18n, workspace.legend_conditioning),
    };
    view! {
        <div class="workspace-legend" id="workspace-legend" data-measure=match measure {
            Measure::MinTension => "tension",
            Measure::Conditioning => "conditioning",
        }>
            <span class="legend-title">{label}</span>
            {match range {
                Some((lo, hi)) => {
                    leptos::either::Either::Left(
                        view! {
                            <span class="legend-low">{format!("{}{unit}", fixed(lo, decimals))}</span>
                            <span class="ramp" aria-hidden="true"></span>
                            <span class="legend-high">{format!("{}{unit}", fixed(hi, decimals))}</span>
                        },
                    )
                }
                None => leptos::either::Either::Right(view! { <span>{text(i18n, |l| td_string!(l, workspace.none_reachable))}</span> }),
            }}
            <span class="swatch out"></span>
            <span>{text(i18n, |l| td_string!(l, workspace.out))}</span>
            <span class="swatch platform-dot"></span>
            <span>{text(i18n, |l| td_string!(l, workspace.platform))}</span>
        </div>
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cablebot_shared::{SuspendedConfig, SuspendedDesign};

    #[test]
    fn the_middle_is_reachable_the_corners_are_not_and_higher_slices_are_smaller() {
        let design = SuspendedDesign::new(SuspendedConfig::default()).expect("the default design is valid");
        let home = design.home();
        let map = slice(&design, home.z, Measure::MinTension);
        assert_eq!(map.values.len(), CELLS * CELLS);
        let middle = map.values[(CELLS / 2) * CELLS + CELLS / 2];
        assert!(middle.is_some_and(|t| t > 0.0), "{middle:?}");
        assert_eq!(map.values[0], None, "a corner cell sits under a coil");
        let (lo, hi) = map.range.expect("some cells are reachable");
        assert!(lo <= hi);
        let count = |m: &Slice| m.values.iter().flatten().count();
        let low = slice(&design, 0.3, Measure::Conditioning);
        let high = slice(&design, home.z + 0.6, Measure::Conditioning);
        assert!(count(&low) > 0);
        assert_ne!(count(&low), count(&high), "the reachable area changes with the height");
    }
}
