//! With a teacher PIN, the teacher chooses which device may be the platform phone (its signals can stop the
//! robot and drive programs): the connected devices, each with "make it the platform phone", and "none".

use crate::client;
use crate::components::session::polled_devices;
use crate::i18n::*;
use crate::text::{text, SaidErrorLine};
use crate::wire::{PlatformDesignateRequest, PlatformState, Said};
use leptos::prelude::*;
use leptos::task::spawn_local;

#[component]
pub fn DesignateList(state: RwSignal<Option<PlatformState>>) -> impl IntoView {
    let i18n = use_i18n();
    let (devices, _) = polled_devices();
    let error = RwSignal::new(None::<Said>);
    let designate = move |device: Option<String>| {
        error.set(None);
        spawn_local(async move {
            let request = PlatformDesignateRequest { client: device };
            match client::post::<_, PlatformState>("/api/platform/designate", &request).await {
                Ok(mut answer) => {
                    answer.samples.clear();
                    state.set(Some(answer));
                }
                Err(failure) => error.set(Some(failure.into())),
            }
        })
    };
    let designated = move || state.with(|s| s.as_ref().and_then(|s| s.designated.clone()));
    let rows = move || {
        let chosen = designated();
        devices
            .get()
            .into_iter()
            .map(|device| {
                let is_chosen = chosen.as_deref() == Some(device.id.as_str());
                let id = device.id.clone();
                let label = device.name.clone().unwrap_or_else(|| device.id.clone());
                view! {
                    <li class="device" class:designated=is_chosen data-id=device.id.clone()>
                        <span class="name">{label}</span>
                        <button
                            type="button"
                            class="designate"
                            disabled=is_chosen
                            on:click=move |_| designate(Some(id.clone()))
                        >
                            {text(i18n, |l| td_string!(l, platform.designate))}
                        </button>
                    </li>
                }
            })
            .collect_view()
    };
    view! {
        <div class="platform-designate" id="platform-designate">
            <p class="hint">{text(i18n, |l| td_string!(l, platform.designate_label))}</p>
            <p id="platform-designated">
                {move || match designated() {
                    Some(client) => t_string!(i18n, platform.designated, client = client).to_string(),
                    None => t_string!(i18n, platform.designated_none).to_string(),
                }}
            </p>
            <ul class="device-list">{rows}</ul>
            <button type="button" id="platform-designate-none" on:click=move |_| designate(None)>
                {text(i18n, |l| td_string!(l, platform.designate_nobody))}
            </button>
            <SaidErrorLine error />
        </div>
    }
}
