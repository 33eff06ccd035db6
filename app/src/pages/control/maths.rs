//! The maths view: for the pose the robot is in now, each cable's Pythagoras with the numbers plugged in, the
//! motor order, how well the lengths agree, and the tensions that hold the weight. Rendered as MathML.

use crate::format::fixed;
use crate::i18n::*;
use crate::live::use_live;
use crate::text::text;
use cablebot_shared::{coil_name, RobotDesign, Vec3, WinchModel};
use leptos::prelude::*;

/// One cable's numbers at the current pose.
#[derive(Clone, PartialEq)]
struct CableMaths {
    name: char,
    anchor: Vec3,
    length: f64,
    winch: WinchModel,
    steps: f64,
    tension: Option<f64>,
    /// Unit vector from the platform to the coil.
    direction: Vec3,
}

#[component]
pub fn Maths() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let maths = Memo::new(move |_| {
        let p = live.position()?;
        let design = live.design()?;
        let tensions = design.statics(&p).ok().map(|r| r.tensions_n.as_slice().to_vec());
        let sigma = design.sigma_min(&p);
        let cables = design
            .coils()
            .iter()
            .zip(design.winches())
            .enumerate()
            .map(|(i, (anchor, winch))| {
                let to_coil = anchor - p;
                let length = to_coil.norm();
                CableMaths {
                    name: coil_name(i),
                    anchor: *anchor,
                    length,
                    winch: *winch,
                    steps: winch.length_to_steps(length).unwrap_or(f64::NAN),
                    tension: tensions.as_ref().and_then(|t| t.get(i).copied()),
                    direction: to_coil / length,
                }
            })
            .collect::<Vec<_>>();
        Some((p, cables, sigma))
    });
    let residual = move || live.state.with(|s| s.residual_mm);
    let statics = move || live.robot.with(|info| info.robot.statics);

    // The block's elements are made once and only their numbers follow the pose: rebuilding an element
    // drops its attributes for an instant (tabindex included), which takes a keyboard user's focus away.
    let known = move || maths.with(Option::is_some);
    let lengths = move || {
        maths.with(|m| {
            m.as_ref()
                .map(|(p, cables, _)| cables.iter().map(|c| length_formula(*p, c)).collect_view())
        })
    };
    let steps = move || {
        maths.with(|m| {
            m.as_ref()
                .map(|(_, cables, _)| cables.iter().map(motor_formula).collect_view())
        })
    };
    let sigma = move || maths.with(|m| m.as_ref().map_or(f64::NAN, |(_, _, sigma)| *sigma));
    let pull = move || {
        maths.with(|m| {
            m.as_ref().map_or(Vec3::zeros(), |(_, cables, _)| {
                cables
                    .iter()
                    .filter_map(|c| c.tension.map(|t| c.direction * t))
                    .fold(Vec3::zeros(), |sum, f| sum + f)
            })
        })
    };
    let pull_text = move || {
        let pull = pull();
        format!("({}, {}, {})", fixed(pull.x, 2), fixed(pull.y, 2), fixed(pull.z, 2))
    };
    let weight = move || format!("{:.2}", statics().weight_n());
    let tensions = move || {
        maths.with(|m| {
            m.as_ref()
                .map(|(_, cables, _)| {
                    cables
                        .iter()
                        .map(|c| {
                            format!(
                                "t{} = {}",
                                c.name,
                                c.tension.map(|t| format!("{t:.2} N")).unwrap_or_else(|| "–".into()),
                            )
                        })
                        .collect::<Vec<_>>()
                        .join(" · ")
                })
                .unwrap_or_default()
        })
    };

    view! {
        <>
            <p class="empty" hidden=known>{text(i18n, |l| td_string!(l, maths.unknown))}</p>
            <div class="maths-known" hidden=move || !known()>
                // The formulas may scroll sideways on a phone: focusable, so a keyboard can scroll them.
                <h3 id="maths-lengths-title">{text(i18n, |l| td_string!(l, maths.pythagoras))}</h3>
                <div class="formulas" id="maths-lengths" tabindex="0" role="group" aria-labelledby="maths-lengths-title">
                    {lengths}
                </div>
                <h3 id="maths-steps-title">{text(i18n, |l| td_string!(l, maths.motor))}</h3>
                <div class="formulas" id="maths-steps" tabindex="0" role="group" aria-labelledby="maths-steps-title">
                    {steps}
                </div>
                <h3>{text(i18n, |l| td_string!(l, maths.consistency))}</h3>
                <p id="maths-residual">
                    {move || t!(i18n, maths.residual, mm = format!("{:.1}", residual().unwrap_or(f64::NAN)))}
                    " "
                    {move || {
                        let sigma = sigma();
                        t!(i18n, maths.sigma, sigma = format!("{sigma:.2}"), mm = format!("{:.1}", 1.0 / sigma))
                    }}
                </p>
                <h3>{text(i18n, |l| td_string!(l, maths.equilibrium))}</h3>
                <math display="block" class="formula" id="maths-equilibrium">
                    <munder>
                        <mo>"∑"</mo>
                        <mi>"i"</mi>
                    </munder>
                    <msub>
                        <mi>"t"</mi>
                        <mi>"i"</mi>
                    </msub>
                    <msub>
                        <mover>
                            <mi>"u"</mi>
                            <mo>"→"</mo>
                        </mover>
                        <mi>"i"</mi>
                    </msub>
                    <mo>"="</mo>
                    <mn>{pull_text}</mn>
                    <mtext>" N "</mtext>
                    <mo>"≈"</mo>
                    <mi>"m"</mi>
                    <mi>"g"</mi>
                    <mo>"="</mo>
                    <mn>{weight}</mn>
                    <mtext>" N"</mtext>
                </math>
                <p class="hint">{tensions}</p>
            </div>
        </>
    }
}

/// `(x − aₓ)` with the numbers, written so a negative coordinate reads `+ 0.200`, not `− −0.200`.
fn difference(value: f64, anchor: f64) -> impl IntoView {
    let (sign, magnitude) = if anchor < 0.0 { ("+", -anchor) } else { ("−", anchor) };
    view! {
        <msup>
            <mrow>
                <mo>"("</mo>
                <mn>{format!("{value:.3}")}</mn>
                <mo>{sign}</mo>
                <mn>{format!("{magnitude:.3}")}</mn>
                <mo>")"</mo>
            </mrow>
            <mn>"2"</mn>
        </msup>
    }
}

fn length_formula(p: Vec3, c: &CableMaths) -> impl IntoView {
    let (cable, name) = (c.name.to_string(), c.name.to_string());
    view! {
        <math display="block" class="formula" data-cable=cable>
            <msub>
                <mi>"l"</mi>
                <mi>{name}</mi>
            </msub>
            <mo>"="</mo>
            <msqrt>
                {difference(p.x, c.anchor.x)}
                <mo>"+"</mo>
                {difference(p.y, c.anchor.y)}
                <mo>"+"</mo>
                {difference(p.z, c.anchor.z)}
            </msqrt>
            <mo>"="</mo>
            <mn class="result">{format!("{:.3}", c.length)}</mn>
            <mtext>" m"</mtext>
        </math>
    }
}

fn motor_formula(c: &CableMaths) -> impl IntoView {
    let (cable, name) = (c.name.to_string(), c.name.to_string());
    let w = c.winch;
    view! {
        <math display="block" class="formula" data-cable=cable>
            <msub>
                <mi>"ρ"</mi>
                <mi>{name}</mi>
            </msub>
            <mo>"="</mo>
            <mfrac>
                <mrow>
                    <mn>{format!("{:.3}", c.length)}</mn>
                    <mo>"−"</mo>
                    <mn>{format!("{:.3}", w.home_length_m)}</mn>
                </mrow>
                <mrow>
                    <mn>"2"</mn>
                    <mi>"π"</mi>
                    <mo>"·"</mo>
                    <mn>{format!("{:.3}", w.drum_radius_m)}</mn>
                </mrow>
            </mfrac>
            <mo>"·"</mo>
            <mn>{format!("{:.0}", w.steps_per_turn)}</mn>
            <mo>"="</mo>
            <mn class="result">{format!("{:.0}", c.steps)}</mn>
        </math>
    }
}
