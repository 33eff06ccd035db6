//! "Go to": type x, y, z (absolute, or relative to where the platform is) and see at once — computed in the
//! browser with the same geometry code as the server — the cable lengths, motor steps, tensions and whether
//! the point can be reached. Nothing is sent until Go.

use crate::components::block::Block;
use crate::components::decimal_input::DecimalInput;
use crate::components::move_curves_owner::CurvesOwner;
use crate::components::move_curves_slot::MoveCurvesSlot;
use crate::components::refusal::refusal_text;
use crate::components::session::LockNote;
use crate::format::{fixed3, parse_number};
use crate::i18n::*;
use crate::live::{use_live, ControlKind};
use crate::text::text;
use crate::wire::MoveRequest;
use cablebot_shared::{coil_name, Refusal, RobotDesign, Vec3};
use leptos::either::EitherOf5;
use leptos::prelude::*;

/// What the typed target would do.
#[derive(Clone, PartialEq)]
enum Preview {
    /// A field is not a number.
    NotANumber {
        field: &'static str,
    },
    /// Relative move while the position is unknown.
    PositionUnknown,
    /// The server's configuration is not a usable design.
    NoDesign,
    Unreachable {
        target: Vec3,
        refusal: Refusal,
    },
    Reachable {
        target: Vec3,
        cables: Vec<CablePreview>,
    },
}

#[derive(Clone, PartialEq)]
struct CablePreview {
    name: char,
    length: f64,
    /// Change from the current length (m), if known.
    change: Option<f64>,
    steps: i64,
    tension: f64,
}

#[component]
pub fn GoToBlock() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    // Starts at the current position (or home), so Go without typing goes nowhere surprising.
    let start = live.state.with_untracked(|s| s.position).unwrap_or_else(|| {
        let home = live.robot.with_untracked(|info| info.robot.home);
        [home.x, home.y, home.z]
    });
    let fields = [0, 1, 2].map(|i| RwSignal::new(fixed3(start[i])));
    let relative = RwSignal::new(false);
    let switch_mode = move |checked: bool| {
        // Keep the meaning of what is typed sensible when the mode flips: absolute point ↔ zero shift.
        let base = live.state.with_untracked(|s| s.position);
        for (i, field) in fields.iter().enumerate() {
            match (checked, base) {
                (true, _) => field.set("0".into()),
                (false, Some(p)) => field.set(fixed3(p[i])),
                (false, None) => {}
            }
        }
        relative.set(checked);
    };

    let preview = Memo::new(move |_| {
        let mut typed = [0.0; 3];
        for (i, name) in ["x", "y", "z"].into_iter().enumerate() {
            match fields[i].with(|text| parse_number(text)) {
                Some(value) => typed[i] = value,
                None => return Preview::NotANumber { field: name },
            }
        }
        let target = if relative.get() {
            match live.position() {
                Some(p) => p + Vec3::new(typed[0], typed[1], typed[2]),
                None => return Preview::PositionUnknown,
            }
        } else {
            Vec3::new(typed[0], typed[1], typed[2])
        };
        let Some(design) = live.design() else {
            return Preview::NoDesign;
        };
        match design.check(&target) {
            Err(refusal) => Preview::Unreachable { target, refusal },
            Ok(accepted) => {
                let lengths = accepted.lengths_m.as_slice().to_vec();
                let steps = design
                    .motor_orders(&lengths)
                    .map(|s| s.as_slice().to_vec())
                    .unwrap_or_default();
                let current = live.state.with(|s| s.lengths.clone());
                let cables = lengths
                    .iter()
                    .enumerate()
                    .map(|(i, &length)| CablePreview {
                        name: coil_name(i),
                        length,
                        change: current.get(i).copied().flatten().map(|now| length - now),
                        steps: steps.get(i).copied().unwrap_or_default(),
                        tension: accepted
                            .statics
                            .tensions_n
                            .as_slice()
                            .get(i)
                            .copied()
                            .unwrap_or_default(),
                    })
                    .collect();
                Preview::Reachable { target, cables }
            }
        }
    });
    // The ghost in the picture follows the typing.
    Effect::new(move |_| {
        live.ghost.set(match preview.get() {
            Preview::Reachable { target, .. } | Preview::Unreachable { target, .. } => Some(target),
            _ => None,
        })
    });
    on_cleanup(move || live.ghost.set(None));
    // The move's plots (cable lengths, speeds, tensions over time): a target at least 1 mm away is a move.
    let curves_preview = Signal::derive(move || match preview.get() {
        Preview::Reachable { target, .. } => live
            .position()
            .filter(|p| (target - p).norm() >= 1e-3)
            .map(|p| (p, target)),
        _ => None,
    });

    let go = move |event: leptos::ev::SubmitEvent| {
        event.prevent_default();
        let target = fields.map(|f| f.with_untracked(|text| parse_number(text).unwrap_or(f64::NAN)));
        live.send(
            "/api/move",
            MoveRequest {
                target,
                relative: relative.get_untracked(),
            },
        );
    };
    let can_go =
        move || matches!(preview.get(), Preview::Reachable { .. }) && live.lock(ControlKind::Cartesian).is_none();

    view! {
        <Block id="goto" title=move || text(i18n, |l| td_string!(l, goto.title))>
            <form class="goto" on:submit=go novalidate>
                <div class="xyz">
                    {["x", "y", "z"]
                        .into_iter()
                        .enumerate()
                        .map(|(i, name)| {
                            let id = format!("goto-{name}");
                            view! {
                                <label for=id.clone()>{name} " (m)"</label>
                                <DecimalInput value={fields[i]} {..} id=id name=name />
                            }
                        })
                        .collect_view()}
                </div>
                <label class="check">
                    <input
                        type="checkbox"
                        id="goto-relative"
                        prop:checked=move || relative.get()
                        on:change=move |event| switch_mode(event_target_checked(&event))
                    />
                    {text(i18n, |l| td_string!(l, goto.relative))}
                </label>
                <div class="preview" id="goto-preview" aria-live="polite">
                    {move || preview_view(i18n, preview.get())}
                </div>
                <MoveCurvesSlot owner=CurvesOwner::GoTo preview=curves_preview />
                <LockNote kind=ControlKind::Cartesian />
                <button
                    type="submit"
                    class="primary wide"
                    id="goto-go"
                    disabled=move || !can_go()
                    hidden=move || live.hidden_by_challenge(ControlKind::Cartesian)
                >
                    {text(i18n, |l| td_string!(l, goto.go))}
                </button>
            </form>
        </Block>
    }
}

/// `+5.0`, `-2.3`, and `0.0` rather than `-0.0` for no change.
fn centimetres_change(metres: f64) -> String {
    let cm = metres * 100.0;
    if cm.abs() < 0.05 {
        "0.0".into()
    } else {
        format!("{cm:+.1}")
    }
}

fn preview_view(i18n: leptos_i18n::I18nContext<Locale>, preview: Preview) -> impl IntoView {
    match preview {
        Preview::NotANumber { field } => EitherOf5::A(view! {
            <p class="preview-status refused">{t!(i18n, goto.not_a_number, field = field)}</p>
        }),
        Preview::PositionUnknown => EitherOf5::B(
            view! { <p class="preview-status refused">{text(i18n, |l| td_string!(l, goto.position_unknown))}</p> },
        ),
        Preview::NoDesign => EitherOf5::C(
            view! { <p class="preview-status refused">{text(i18n, |l| td_string!(l, goto.no_design))}</p> },
        ),
        Preview::Unreachable { target, refusal } => {
            let why = refusal_text(i18n.get_locale(), &refusal);
            EitherOf5::D(view! {
                <p class="preview-status refused" data-reachable="false">
                    <strong>{text(i18n, |l| td_string!(l, goto.unreachable))}</strong>
                    " "
                    {format!("({:.3}, {:.3}, {:.3}) m: ", target.x, target.y, target.z)}
                    {why}
                </p>
            })
        }
        Preview::Reachable { target, cables } => EitherOf5::E(view! {
            <p class="preview-status ok" data-reachable="true">
                <strong>{text(i18n, |l| td_string!(l, goto.reachable))}</strong>
                " "
                {format!("({:.3}, {:.3}, {:.3}) m", target.x, target.y, target.z)}
            </p>
            <table class="preview-table">
                <thead>
                    <tr>
                        <th scope="col">{text(i18n, |l| td_string!(l, status.coil))}</th>
                        <th scope="col">{text(i18n, |l| td_string!(l, goto.length))}</th>
                        <th scope="col">{text(i18n, |l| td_string!(l, goto.change))}</th>
                        <th scope="col">{text(i18n, |l| td_string!(l, goto.steps))}</th>
                        <th scope="col">{text(i18n, |l| td_string!(l, goto.tension))}</th>
                    </tr>
                </thead>
                <tbody>
                    {cables
                        .into_iter()
                        .map(|cable| {
                            view! {
                                <tr data-cable=cable.name.to_string()>
                                    <th scope="row">{cable.name.to_string()}</th>
                                    <td class="length">{format!("{:.3}", cable.length)}</td>
                                    <td class="change">
                                        {cable.change.map(centimetres_change).unwrap_or_default()}
                                    </td>
                                    <td class="steps">{cable.steps}</td>
                                    <td class="tension">{format!("{:.2}", cable.tension)}</td>
                                </tr>
                            }
                        })
                        .collect_view()}
                </tbody>
            </table>
        }),
    }
}
