//! The live picture in words, for whoever cannot see it: where the platform is, which cable is slack or heavily
//! loaded, where the target is. A polite live region speaks them, and it changes only once the robot is at rest
//! and the words have stayed the same for a moment: a screen reader must not be handed 50 states a second.

use crate::format::{fixed, newtons};
use crate::i18n::*;
use crate::live::use_live;
use cablebot_shared::{coil_name, Vec3};
use leptos::prelude::*;

/// From this share of the tension range up a cable counts as heavily loaded: the red end of the picture's colours.
pub const HEAVY_LOAD: f64 = 0.75;

/// Coils all within this distance (m) of the nearest one: the platform is in the middle, near none of them.
const CENTRED_M: f64 = 0.01;

/// A typed target this close to the platform (m) is where the platform is: Go to's fields start there, and
/// "the target is 0.00 m from the platform" would be noise for a screen reader.
const AT_PLATFORM_M: f64 = 0.005;

/// How long the words must stay the same before the live region takes them (a move's start and end, typing).
const SETTLE_MS: u64 = 1000;

/// How loaded a cable is, as the picture colours it and the words tell it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CableLoad {
    /// Below the least tension that keeps it straight.
    Slack,
    /// Taut: 0 at the least tension, 1 at the most a winch may take.
    Taut(f64),
    /// No tension could be computed (position unknown, or no equilibrium here).
    Unknown,
}

/// Cable load from its tension and the configured bounds (N).
pub fn cable_load(tension: Option<f64>, min_n: f64, max_n: f64) -> CableLoad {
    match tension {
        Some(t) if t >= min_n => CableLoad::Taut(((t - min_n) / (max_n - min_n)).clamp(0.0, 1.0)),
        Some(_) => CableLoad::Slack,
        None => CableLoad::Unknown,
    }
}

/// What the picture shows, as facts; [`words`] says them in the page's language.
#[derive(Clone, Debug, PartialEq)]
pub struct Facts {
    pub platform: Option<Vec3>,
    /// The coil closest to the platform, and how far it is (m).
    pub nearest_coil: Option<(char, f64)>,
    /// Every coil is about as far as the nearest one.
    pub centred: bool,
    /// `None` when the tensions are unknown.
    pub slack: Option<Vec<char>>,
    /// Heavily loaded cables with their tension (N).
    pub heavy: Vec<(char, f64)>,
    pub max_tension_n: f64,
    /// The target typed in "Go to", and its distance from the platform (m); none while it is where the platform is.
    pub ghost: Option<(Vec3, Option<f64>)>,
    /// The challenge's target, its success radius and the platform's distance from it (m).
    pub goal: Option<(Vec3, f64, Option<f64>)>,
}

/// The facts of one frame of the picture.
pub fn facts(
    coils: &[Vec3],
    platform: Option<Vec3>,
    tensions: Option<&[f64]>,
    (min_n, max_n): (f64, f64),
    ghost: Option<Vec3>,
    goal: Option<(Vec3, f64)>,
) -> Facts {
    let distances: Vec<(char, f64)> = platform
        .map(|p| {
            coils
                .iter()
                .enumerate()
                .map(|(i, c)| (coil_name(i), (c - p).norm()))
                .collect()
        })
        .unwrap_or_default();
    let nearest_coil = distances.iter().copied().min_by(|a, b| a.1.total_cmp(&b.1));
    let centred = nearest_coil.is_some_and(|(_, near)| distances.iter().all(|(_, d)| d - near <= CENTRED_M));
    let loads: Option<Vec<(char, f64, CableLoad)>> = tensions.map(|t| {
        t.iter()
            .enumerate()
            .map(|(i, &t)| (coil_name(i), t, cable_load(Some(t), min_n, max_n)))
            .collect()
    });
    let distance = |target: Vec3| platform.map(|p| (target - p).norm());
    Facts {
        platform,
        nearest_coil,
        centred,
        slack: loads.as_ref().map(|loads| {
            loads
                .iter()
                .filter(|(_, _, load)| *load == CableLoad::Slack)
                .map(|(name, _, _)| *name)
                .collect()
        }),
        heavy: loads
            .iter()
            .flatten()
            .filter(|(_, _, load)| matches!(load, CableLoad::Taut(share) if *share >= HEAVY_LOAD))
            .map(|(name, t, _)| (*name, *t))
            .collect(),
        max_tension_n: max_n,
        ghost: ghost
            .map(|g| (g, distance(g)))
            .filter(|(_, away)| away.is_none_or(|d| d >= AT_PLATFORM_M)),
        goal: goal.map(|(target, radius)| (target, radius, distance(target))),
    }
}

/// The facts in sentences, in the page's language.
pub fn words(i18n: leptos_i18n::I18nContext<Locale>, facts: &Facts) -> String {
    let mut sentences: Vec<String> = Vec::new();
    match (facts.platform, facts.nearest_coil) {
        (Some(p), Some((_, away))) if facts.centred => sentences.push(
            t_string!(
                i18n,
                picture.words_platform_centred,
                x = fixed(p.x, 2),
                y = fixed(p.y, 2),
                z = fixed(p.z, 2),
                distance = fixed(away, 2)
            )
            .to_string(),
        ),
        (Some(p), Some((coil, away))) => sentences.push(
            t_string!(
                i18n,
                picture.words_platform,
                x = fixed(p.x, 2),
                y = fixed(p.y, 2),
                z = fixed(p.z, 2),
                coil = coil.to_string(),
                distance = fixed(away, 2)
            )
            .to_string(),
        ),
        _ => sentences.push(t_string!(i18n, picture.words_unknown).to_string()),
    }
    match &facts.slack {
        None if facts.platform.is_some() => sentences.push(t_string!(i18n, picture.words_no_tensions).to_string()),
        None => {}
        Some(slack) if slack.is_empty() && facts.heavy.is_empty() => {
            sentences.push(t_string!(i18n, picture.words_balanced).to_string())
        }
        Some(slack) => {
            for cable in slack {
                sentences.push(t_string!(i18n, picture.words_slack, cable = cable.to_string()).to_string());
            }
            for (cable, tension) in &facts.heavy {
                sentences.push(
                    t_string!(
                        i18n,
                        picture.words_heavy,
                        cable = cable.to_string(),
                        tension = newtons(*tension),
                        limit = newtons(facts.max_tension_n)
                    )
                    .to_string(),
                );
            }
        }
    }
    if let Some((target, away)) = facts.ghost {
        sentences.push(match away {
            Some(away) => t_string!(
                i18n,
                picture.words_target,
                x = fixed(target.x, 2),
                y = fixed(target.y, 2),
                z = fixed(target.z, 2),
                distance = fixed(away, 2)
            )
            .to_string(),
            None => t_string!(
                i18n,
                picture.words_target_only,
                x = fixed(target.x, 2),
                y = fixed(target.y, 2),
                z = fixed(target.z, 2)
            )
            .to_string(),
        });
    }
    if let Some((target, radius, away)) = facts.goal {
        sentences.push(
            t_string!(
                i18n,
                picture.words_goal,
                x = fixed(target.x, 2),
                y = fixed(target.y, 2),
                z = fixed(target.z, 2),
                radius = fixed(radius, 2),
                distance = away.map(|d| fixed(d, 2)).unwrap_or_else(|| "?".into())
            )
            .to_string(),
        );
    }
    sentences.join(" ")
}

/// The words under the picture: what it shows at rest, "moving" while the robot moves.
#[component]
pub fn PictureWords(facts: Memo<Facts>) -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let moving = Memo::new(move |_| live.state.with(|s| s.motion.is_some() || s.moving));
    let current = Memo::new(move |_| {
        if moving.get() {
            t_string!(i18n, picture.words_moving).to_string()
        } else {
            facts.with(|f| words(i18n, f))
        }
    });
    // The server and the hydrating browser start from the same snapshot, so both render the same words.
    let spoken = RwSignal::new(current.get_untracked());
    let generation = StoredValue::new(0u64);
    Effect::new(move |_| {
        let next = current.get();
        let mine = generation.get_value().wrapping_add(1);
        generation.set_value(mine);
        #[cfg(feature = "hydrate")]
        set_timeout(
            move || {
                // A newer change restarted the wait; only words that stayed put are spoken.
                if generation.get_value() == mine && spoken.get_untracked() != next {
                    spoken.set(next);
                }
            },
            std::time::Duration::from_millis(SETTLE_MS),
        );
        #[cfg(not(feature = "hydrate"))]
        let _ = (next, SETTLE_MS);
    });
    view! {
        <p class="picture-words" id="picture-words" aria-live="polite" aria-atomic="true">
            {move || spoken.get()}
        </p>
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn corners() -> Vec<Vec3> {
        vec![
            Vec3::new(0.0, 0.0, 2.0),
            Vec3::new(3.0, 0.0, 2.0),
            Vec3::new(3.0, 3.0, 2.0),
            Vec3::new(0.0, 3.0, 2.0),
        ]
    }

    #[test]
    fn a_cable_under_the_least_tension_is_slack_and_one_near_the_most_is_heavy() {
        let f = facts(
            &corners(),
            Some(Vec3::new(0.5, 0.6, 1.0)),
            Some(&[9.0, 0.1, 2.0, 7.5]),
            (0.2, 10.0),
            None,
            None,
        );
        assert_eq!(f.slack, Some(vec!['B']));
        // 7.5 N is (7.5 − 0.2) / 9.8 ≈ 0.745 of the range: just below heavy.
        assert_eq!(f.heavy, vec![('A', 9.0)]);
        assert_eq!(f.nearest_coil.map(|(c, _)| c), Some('A'));
        assert!(!f.centred);
    }

    #[test]
    fn in_the_middle_no_coil_is_called_the_nearest() {
        let f = facts(
            &corners(),
            Some(Vec3::new(1.5, 1.502, 1.0)),
            None,
            (0.2, 10.0),
            None,
            None,
        );
        assert!(f.centred);
        let f = facts(
            &corners(),
            Some(Vec3::new(1.5, 1.52, 1.0)),
            None,
            (0.2, 10.0),
            None,
            None,
        );
        assert!(!f.centred);
    }

    #[test]
    fn unknown_tensions_are_not_called_balanced() {
        let f = facts(
            &corners(),
            Some(Vec3::new(1.5, 1.5, 1.0)),
            None,
            (0.2, 10.0),
            None,
            None,
        );
        assert_eq!(f.slack, None);
        assert!(f.heavy.is_empty());
    }

    #[test]
    fn targets_come_with_their_distance_from_the_platform() {
        let platform = Vec3::new(1.0, 1.0, 1.0);
        let target = Vec3::new(1.0, 1.3, 1.4);
        let f = facts(
            &corners(),
            Some(platform),
            None,
            (0.2, 10.0),
            Some(target),
            Some((target, 0.05)),
        );
        let (_, away) = f.ghost.unwrap();
        assert!((away.unwrap() - 0.5).abs() < 1e-12);
        let (_, radius, away) = f.goal.unwrap();
        assert_eq!(radius, 0.05);
        assert!((away.unwrap() - 0.5).abs() < 1e-12);
        // Without a position there is no distance, but the target is still told.
        let f = facts(&corners(), None, None, (0.2, 10.0), Some(target), None);
        assert_eq!(f.ghost, Some((target, None)));
        assert_eq!(f.nearest_coil, None);
    }

    #[test]
    fn a_target_where_the_platform_is_is_not_told() {
        let platform = Vec3::new(1.0, 1.0, 1.0);
        let here = facts(&corners(), Some(platform), None, (0.2, 10.0), Some(platform), None);
        assert_eq!(here.ghost, None);
        let near = Vec3::new(1.0, 1.0, 1.0 + 2.0 * AT_PLATFORM_M);
        let f = facts(&corners(), Some(platform), None, (0.2, 10.0), Some(near), None);
        assert!(f.ghost.is_some());
    }

    #[test]
    fn the_load_share_runs_from_the_least_to_the_most_tension() {
        assert_eq!(cable_load(Some(0.2), 0.2, 10.0), CableLoad::Taut(0.0));
        assert_eq!(cable_load(Some(12.0), 0.2, 10.0), CableLoad::Taut(1.0));
        assert_eq!(cable_load(Some(0.19), 0.2, 10.0), CableLoad::Slack);
        assert_eq!(cable_load(None, 0.2, 10.0), CableLoad::Unknown);
    }
}
