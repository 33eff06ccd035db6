//! The platform phone's page (`/platform`): one Start button, then the phone streams its motion sensors to
//! the robot over `/api/platform/ws` (docs/PLATFORM_PHONE.md) and shows what it sends.
//!
//! The streaming itself is `public/platform.js`, a plain script of a few kilobytes: it must run at 60 Hz on
//! any phone, also before (or without) the WASM bundle, and written in Rust it would bring web-sys' motion,
//! orientation, WebSocket and wake-lock bindings into the one bundle every page of every student downloads.
//! This component renders what the script needs in the page's language: the labels, and as hidden
//! `data-text` elements the sentences it fills in (`{name}` marks where a number goes), which follow the
//! language switch because Leptos renders them like any other text.

use crate::i18n::*;
use crate::text::text;
use crate::wire::Said;
use leptos::prelude::*;
use leptos_meta::Title;

/// The sentences the script shows, by the key it asks for.
type Template = (&'static str, fn(Locale) -> String);

/// Every sentence the script can show: its states, the refusal of each sample (`SampleRefusal` codes) and of
/// the connection (the `said` of a `refused` message).
const TEMPLATES: &[Template] = &[
    ("state_idle", |l| td_string!(l, platform.state_idle).to_string()),
    ("state_permission", |l| {
        td_string!(l, platform.state_permission).to_string()
    }),
    ("state_connecting", |l| {
        td_string!(l, platform.state_connecting).to_string()
    }),
    ("state_waiting", |l| td_string!(l, platform.state_waiting).to_string()),
    ("state_streaming", |l| {
        td_string!(l, platform.state_streaming).to_string()
    }),
    ("state_retry", |l| {
        td_string!(l, platform.state_retry, seconds = "{seconds}").to_string()
    }),
    ("state_refused", |l| {
        td_string!(l, platform.state_refused, reason = "{reason}", seconds = "{seconds}").to_string()
    }),
    ("state_ended", |l| {
        td_string!(l, platform.state_ended, reason = "{reason}").to_string()
    }),
    ("state_stopped", |l| td_string!(l, platform.state_stopped).to_string()),
    ("no_sensor", |l| td_string!(l, platform.no_sensor).to_string()),
    ("permission_denied", |l| {
        td_string!(l, platform.permission_denied).to_string()
    }),
    ("rate", |l| td_string!(l, platform.rate, rate = "{rate}").to_string()),
    ("none", |l| td_string!(l, platform.none).to_string()),
    ("wake_on", |l| td_string!(l, platform.wake_on).to_string()),
    ("wake_off", |l| td_string!(l, platform.wake_off).to_string()),
    ("non_finite", |l| {
        td_string!(l, platform.refusal_non_finite, field = "{field}").to_string()
    }),
    ("out_of_range", |l| {
        td_string!(
            l,
            platform.refusal_out_of_range,
            field = "{field}",
            value = "{value}",
            limit = "{limit}"
        )
        .to_string()
    }),
    ("not_after_previous", |l| {
        td_string!(
            l,
            platform.refusal_not_after_previous,
            t = "{t_ms}",
            previous = "{previous_ms}"
        )
        .to_string()
    }),
    ("flood", |l| {
        td_string!(l, platform.refusal_flood, limit = "{limit_per_s}").to_string()
    }),
    ("malformed", |l| {
        td_string!(l, platform.malformed, reason = "{reason}").to_string()
    }),
    ("platform_taken", |l| {
        crate::said::said(
            l,
            &Said::PlatformTaken {
                client: "{client}".into(),
            },
        )
    }),
    ("simulated_phone_on_platform", |l| {
        crate::said::said(l, &Said::SimulatedPhoneOnPlatform)
    }),
    ("platform_not_designated", |l| {
        crate::said::said(l, &Said::PlatformNotDesignated)
    }),
    ("platform_replaced", |l| crate::said::said(l, &Said::PlatformReplaced)),
    ("platform_undesignated", |l| {
        crate::said::said(l, &Said::PlatformUndesignated)
    }),
];

#[component]
pub fn PlatformPage() -> impl IntoView {
    let i18n = use_i18n();
    let templates = TEMPLATES
        .iter()
        .map(|&(key, make)| view! { <span data-text=key>{move || make(i18n.get_locale())}</span> })
        .collect_view();
    // The script owns the `hidden` attributes, the empty spans and `data-state`; Leptos owns every other text.
    view! {
        <Title text=move || t_string!(i18n, platform.title) />
        <h1>{text(i18n, |l| td_string!(l, platform.title))}</h1>
        <section class="platform-page" id="platform" data-state="idle">
            <p class="help">{text(i18n, |l| td_string!(l, platform.help))}</p>
            // Shown by the script when the page is not a secure context, with the robot's HTTPS address for
            // this page when it has one (`GET /api/addresses`), or the sentence that it has none.
            <div class="refused platform-insecure" id="platform-insecure" hidden=true>
                <p>{text(i18n, |l| td_string!(l, platform.insecure))}</p>
                <p id="platform-secure" hidden=true>
                    {text(i18n, |l| td_string!(l, platform.secure_address))} " "
                    <a id="platform-secure-link" href="/platform"></a>
                </p>
                <p id="platform-no-secure" hidden=true>
                    {text(i18n, |l| td_string!(l, platform.no_secure_address))}
                </p>
            </div>
            <button type="button" class="primary platform-start" id="platform-start">
                {text(i18n, |l| td_string!(l, platform.start))}
            </button>
            <button type="button" class="wide platform-stop" id="platform-stop" hidden=true>
                {text(i18n, |l| td_string!(l, platform.stop_sending))}
            </button>
            <p class="refused platform-note" id="platform-note" role="alert"></p>
            <dl class="platform-sent">
                <dt>{text(i18n, |l| td_string!(l, platform.connection_label))}</dt>
                <dd><span id="platform-state" role="status"></span></dd>
                <dt>{text(i18n, |l| td_string!(l, platform.rate_label))}</dt>
                <dd><span id="platform-rate"></span></dd>
                <dt>{text(i18n, |l| td_string!(l, platform.accepted_label))}</dt>
                <dd><span id="platform-accepted"></span></dd>
                <dt>{text(i18n, |l| td_string!(l, platform.refused_label))}</dt>
                <dd><span id="platform-refused"></span></dd>
                <dt>{text(i18n, |l| td_string!(l, platform.last_refusal_label))}</dt>
                <dd><span id="platform-last-refusal"></span></dd>
                <dt>{text(i18n, |l| td_string!(l, platform.screen_label))}</dt>
                <dd><span id="platform-screen"></span></dd>
            </dl>
            <details class="platform-certificate" id="platform-certificate">
                <summary>{text(i18n, |l| td_string!(l, platform.certificate_title))}</summary>
                <p>{text(i18n, |l| td_string!(l, platform.certificate))}</p>
            </details>
            <div class="platform-texts" id="platform-texts" hidden=true>{templates}</div>
            // `defer`: it runs once the page is parsed, whether or not the bundle ever arrives.
            <script src="/platform.js" defer=true></script>
        </section>
    }
}

#[cfg(test)]
mod tests {
    use super::TEMPLATES;
    use crate::i18n::Locale;
    use crate::wire::Said;

    #[test]
    fn every_sentence_of_the_script_exists_in_both_languages_with_its_marks() {
        for (key, make) in TEMPLATES {
            let (en, fr) = (make(Locale::en), make(Locale::fr));
            assert!(!en.is_empty() && !fr.is_empty(), "{key}");
            // A sentence with numbers keeps the same marks in French, for the script to fill in.
            let marks = |s: &str| {
                let mut found: Vec<String> = s
                    .split('{')
                    .skip(1)
                    .filter_map(|rest| rest.split_once('}').map(|(name, _)| name.to_string()))
                    .collect();
                found.sort();
                found
            };
            assert_eq!(marks(&en), marks(&fr), "{key}: {en} / {fr}");
        }
        // Every code the socket can send has its sentence, and the sentence names the numbers the message has.
        use cablebot_shared::sensors::{SampleField, SampleRefusal};
        let field = SampleField::AccelerationX;
        let refusals = [
            SampleRefusal::NonFinite { field },
            SampleRefusal::OutOfRange {
                field,
                value: 250.0,
                limit: 200.0,
            },
            SampleRefusal::NotAfterPrevious {
                t_ms: 1.0,
                previous_ms: 2.0,
            },
            SampleRefusal::Flood { limit_per_s: 250 },
        ];
        let saids = [
            Said::PlatformTaken { client: "c-1".into() },
            Said::SimulatedPhoneOnPlatform,
            Said::PlatformNotDesignated,
            Said::PlatformReplaced,
            Said::PlatformUndesignated,
        ];
        let messages = refusals
            .iter()
            .map(|r| serde_json::to_value(r).expect("JSON"))
            .chain(saids.iter().map(|s| serde_json::to_value(s).expect("JSON")));
        for message in messages {
            let code = message["code"].as_str().expect("a code");
            let (_, make) = TEMPLATES
                .iter()
                .find(|(key, _)| *key == code)
                .unwrap_or_else(|| panic!("no sentence for {code}"));
            for (name, _) in message
                .as_object()
                .expect("an object")
                .iter()
                .filter(|(name, _)| *name != "code")
            {
                assert!(
                    make(Locale::en).contains(&format!("{{{name}}}")),
                    "{code} does not show {name}"
                );
            }
        }
        assert!(TEMPLATES.iter().any(|(key, _)| *key == "malformed"));
    }
}
