//! Setup: where the coils are — typed in, or measured with a tape and solved by trilateration.

mod coordinates;
mod drum;
mod trilateration;

use crate::components::session::TeacherOnlyNote;
use crate::components::status::StatusBlock;
use crate::i18n::*;
use crate::text::text;
use leptos::prelude::*;
use leptos_meta::Title;

#[component]
pub fn SetupPage() -> impl IntoView {
    let i18n = use_i18n();
    view! {
        <Title text=move || t_string!(i18n, nav.setup) />
        <h1>{text(i18n, |l| td_string!(l, nav.setup))}</h1>
        <TeacherOnlyNote />
        <div class="blocks">
            <StatusBlock />
            <coordinates::CoordinatesBlock />
            <drum::DrumBlock />
            <trilateration::TrilaterationBlock />
        </div>
    }
}

/// The header of a table with one row per coil and its x, y, z in metres.
#[component]
fn CoordinateHeader() -> impl IntoView {
    let i18n = use_i18n();
    view! {
        <thead>
            <tr>
                <th scope="col">{text(i18n, |l| td_string!(l, status.coil))}</th>
                <th scope="col">"x (m)"</th>
                <th scope="col">"y (m)"</th>
                <th scope="col">"z (m)"</th>
            </tr>
        </thead>
    }
}

/// Sends new coil coordinates; on success the whole page (previews, picture) uses them at once.
pub fn save_coils(live: crate::live::Live, coils: Vec<[f64; 3]>, saved_text: String) {
    live.send_then(
        "/api/robot/coils",
        crate::wire::CoilsRequest { coils },
        move |live, info: crate::wire::RobotInfo| {
            live.robot.set(info);
            live.notice.set(Some(crate::live::Notice::Done { what: saved_text }));
        },
    );
}
