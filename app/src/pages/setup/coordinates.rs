//! The coil coordinates the server knows: view, edit (checked as you type), save.

use crate::components::block::Block;
use crate::components::decimal_input::DecimalInput;
use crate::format::{fixed3, parse_number};
use crate::i18n::*;
use crate::live::use_live;
use crate::text::text;
use cablebot_shared::{coil_name, SuspendedDesign, Vec3};
use leptos::either::Either;
use leptos::prelude::*;

#[component]
pub fn CoordinatesBlock() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let initial = live.robot.with_untracked(|info| info.robot.coils.clone());
    let fields: Vec<[RwSignal<String>; 3]> = initial
        .iter()
        .map(|c| [c.x, c.y, c.z].map(|v| RwSignal::new(fixed3(v))))
        .collect();
    let fields = StoredValue::new(fields);
    // When the server's coordinates change (a save from here or from another phone), show them.
    Effect::new(move |_| {
        let coils = live.robot.with(|info| info.robot.coils.clone());
        fields.with_value(|rows| {
            for (row, coil) in rows.iter().zip(&coils) {
                for (field, v) in row.iter().zip([coil.x, coil.y, coil.z]) {
                    field.set(fixed3(v));
                }
            }
        });
    });
    // The typed coordinates, or the first problem with them (the field and why).
    let checked = Memo::new(move |_| -> Result<Vec<[f64; 3]>, String> {
        let mut coils = Vec::new();
        for (i, row) in fields.get_value().iter().enumerate() {
            let mut point = [0.0; 3];
            for (k, field) in row.iter().enumerate() {
                let name = format!("{}.{}", coil_name(i), ["x", "y", "z"][k]);
                point[k] = field
                    .with(|text| parse_number(text))
                    .ok_or_else(|| t_string!(i18n, setup.not_a_number, field = name).to_string())?;
            }
            coils.push(point);
        }
        let mut config = live.robot.with(|info| info.robot.clone());
        config.coils = coils.iter().map(|c| Vec3::new(c[0], c[1], c[2])).collect();
        SuspendedDesign::new(config).map_err(|error| crate::said::geometry(i18n.get_locale(), &error))?;
        Ok(coils)
    });
    let save = move |event: leptos::ev::SubmitEvent| {
        event.prevent_default();
        if let Ok(coils) = checked.get_untracked() {
            super::save_coils(live, coils, t_string!(i18n, setup.coils_saved).to_string());
        }
    };
    view! {
        <Block id="coordinates" title=move || text(i18n, |l| td_string!(l, setup.coordinates_title))>
            <form class="coordinates" on:submit=save novalidate>
                <table class="coordinate-table">
                    <super::CoordinateHeader />
                    <tbody>
                        {fields
                            .get_value()
                            .into_iter()
                            .enumerate()
                            .map(|(i, row)| {
                                let name = coil_name(i);
                                view! {
                                    <tr data-coil=name.to_string()>
                                        <th scope="row">{name.to_string()}</th>
                                        {row
                                            .into_iter()
                                            .enumerate()
                                            .map(|(k, field)| {
                                                let axis = ["x", "y", "z"][k];
                                                view! {
                                                    <td>
                                                        <DecimalInput value={field} {..} id=format!("coil-{name}-{axis}") aria-label=format!("{name} {axis}") />
                                                    </td>
                                                }
                                            })
                                            .collect_view()}
                                    </tr>
                                }
                            })
                            .collect_view()}
                    </tbody>
                </table>
                <p class="check-result" id="coordinates-check" aria-live="polite">
                    {move || match checked.get() {
                        Ok(_) => Either::Left(view! { <span class="ok">{text(i18n, |l| td_string!(l, setup.coordinates_ok))}</span> }),
                        Err(reason) => Either::Right(view! { <span class="refused">{reason}</span> }),
                    }}
                </p>
                <button type="submit" class="primary wide" id="coordinates-save" disabled=move || checked.get().is_err() || !live.may_set_up()>
                    {text(i18n, |l| td_string!(l, setup.save_coordinates))}
                </button>
            </form>
        </Block>
    }
}
