//! Calibration: run each coil until its mark reaches the tripod, then "Save zero" ties the count to the
//! mark's length (1.00 m by default). Then the guided self-calibration (issue 7): record poses, give the
//! tape measurements, fit, apply — its four blocks live in `calibration/`.

mod apply;
mod fit;
mod lazy_bodies;
mod poses;
mod priors;
mod runner;
mod state;

use crate::components::block::Block;
use crate::components::picture::{PictureBlock, UncertaintyOverlay};
use crate::components::session::TeacherOnlyNote;
use crate::components::status::{coil_status_text, CoilDot, StatusBlock};
use crate::format::metres;
use crate::i18n::*;
use crate::live::{use_live, ControlKind};
use crate::text::text;
use crate::wire::{CoilRequest, CoilRunRequest, RestoreRequest, RunDirection};
use lazy_bodies::{ApplyBlock, FitBlock, PosesBlock, PriorsBlock};
use leptos::prelude::*;
use leptos_meta::Title;

#[component]
pub fn CalibrationPage() -> impl IntoView {
    let i18n = use_i18n();
    let selfcal = state::SelfCal::provide(use_live());
    // The live picture on this page draws each coil's 95 % ellipsoid after a fit.
    provide_context(UncertaintyOverlay(selfcal.report));
    view! {
        <Title text=move || t_string!(i18n, nav.calibration) />
        <h1>{text(i18n, |l| td_string!(l, nav.calibration))}</h1>
        <TeacherOnlyNote />
        <div class="blocks">
            <StatusBlock />
            <ZeroBlock />
            // The four self-calibration steps: folded at first, their code fetched when first unfolded.
            <PosesBlock />
            <PriorsBlock />
            <FitBlock />
            <PictureBlock />
            <ApplyBlock />
        </div>
    }
}

#[component]
fn ZeroBlock() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let run =
        move |coil: String, direction: RunDirection| live.send("/api/coil/run", CoilRunRequest { coil, direction });
    let zero = move |coil: String| live.send("/api/coil/zero", CoilRequest { coil });
    // Running a coil is the driver's too; saving its zero and restoring lengths are the teacher's.
    let may_not_run = move || live.lock(ControlKind::Coils).is_some();
    let may_not_set_up = move || !live.may_set_up();
    let home = move |i: usize| {
        live.robot
            .with(|info| info.robot.winches.get(i).map(|w| w.home_length_m))
    };
    let cards = move || {
        live.state.with(|state| {
            state
                .coils
                .iter()
                .enumerate()
                .map(|(i, coil)| {
                    let name = coil.name.clone();
                    let (wind, unwind, zeroing) = (name.clone(), name.clone(), name.clone());
                    let status = coil.status;
                    view! {
                        <li class=format!("zero-card coil-{}", crate::components::status::status_class(status)) data-coil=name.clone()>
                            <p class="name">
                                <CoilDot status />
                                <strong>{name.clone()}</strong>
                                " · "
                                <span class="status-text">{coil_status_text(i18n, status)}</span>
                                " · "
                                {coil.length.map(metres).unwrap_or_else(|| "–".into())}
                            </p>
                            {coil.message.clone().map(|english| {
                                let said = coil.said.clone();
                                let message = move || said.as_ref().map_or_else(|| english.clone(), |said| crate::said::said(i18n.get_locale(), said));
                                view! { <p class="message">{message}</p> }
                            })}
                            <div class="zero-buttons">
                                <button type="button" class="wind" disabled=may_not_run on:click=move |_| run(wind.clone(), RunDirection::Wind)>
                                    {text(i18n, |l| td_string!(l, calibration.wind))}
                                </button>
                                <button type="button" class="unwind" disabled=may_not_run on:click=move |_| run(unwind.clone(), RunDirection::Unwind)>
                                    {text(i18n, |l| td_string!(l, calibration.unwind))}
                                </button>
                                <button type="button" class="stop" on:click=move |_| live.stop()>
                                    {text(i18n, |l| td_string!(l, calibration.stop))}
                                </button>
                                <button type="button" class="zero primary" disabled=may_not_set_up on:click=move |_| zero(zeroing.clone())>
                                    {text(i18n, |l| td_string!(l, calibration.save_zero))}
                                </button>
                            </div>
                            <p class="hint">
                                {t!(i18n, calibration.mark_at, length = home(i).map(metres).unwrap_or_default())}
                            </p>
                        </li>
                    }
                })
                .collect_view()
        })
    };
    let restorable = move || {
        live.state.with(|state| {
            state.restorable.as_ref().map(|lengths| {
                lengths
                    .iter()
                    .map(|l| format!("{l:.3}"))
                    .collect::<Vec<_>>()
                    .join(" · ")
            })
        })
    };
    view! {
        <Block id="zero" title=move || text(i18n, |l| td_string!(l, calibration.title))>
            // After a restart or a re-plug the last known lengths spare a walk to every tripod.
            {move || {
                restorable()
                    .map(|lengths| {
                        view! {
                            <div class="restore">
                                <p>{t!(i18n, calibration.restore_help, lengths = lengths)}</p>
                                <button
                                    type="button"
                                    class="primary wide"
                                    id="restore"
                                    disabled=may_not_set_up
                                    on:click=move |_| live.send("/api/coil/restore", RestoreRequest::default())
                                >
                                    {text(i18n, |l| td_string!(l, calibration.restore))}
                                </button>
                            </div>
                        }
                    })
            }}
            <p class="help">{text(i18n, |l| td_string!(l, calibration.help))}</p>
            <ul class="zero-cards">{cards}</ul>
        </Block>
    }
}
