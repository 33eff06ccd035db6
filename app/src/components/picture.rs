//! The live picture: the robot seen from above and from the side, with tripods, cables coloured by their
//! computed tension, the platform, the target as a ghost and the planned path; after a self-calibration
//! fit, each fitted coil with its 95 % uncertainty ellipsoid (enlarged, the factor written on the picture).

use super::block::Block;
use super::ellipse::{enlargement, shadow};
use super::picture_words::{cable_load, facts, CableLoad, Facts, PictureWords};
use crate::format::{fixed, newtons};
use crate::i18n::*;
use crate::live::use_live;
use crate::text::text;
use cablebot_shared::calibration::ELLIPSOID_95;
use cablebot_shared::{coil_name, CalibrationReport, RobotDesign, Vec3};
use leptos::prelude::*;

/// SVG units per metre: centimetres keep stroke widths readable numbers.
const SCALE: f64 = 100.0;

/// How long (m, at the picture's scale) the largest enlarged semi-axis may be drawn.
const ELLIPSE_ROOM_M: f64 = 0.3;

/// A page that has a calibration fit provides it, and the picture draws its coils' uncertainty.
#[derive(Clone, Copy)]
pub struct UncertaintyOverlay(pub RwSignal<Option<CalibrationReport>>);

#[derive(Clone, Copy, PartialEq)]
enum Projection {
    /// From above: x to the right, y up the screen.
    Top,
    /// From the front: x to the right, z up.
    Side,
}

impl Projection {
    /// The two world coordinates this view shows, across then up.
    fn axes(self) -> (usize, usize) {
        match self {
            Projection::Top => (0, 1),
            Projection::Side => (0, 2),
        }
    }

    /// Screen coordinates (SVG y grows downwards).
    fn project(self, p: &Vec3) -> (f64, f64) {
        match self {
            Projection::Top => (p.x * SCALE, -p.y * SCALE),
            Projection::Side => (p.x * SCALE, -p.z * SCALE),
        }
    }
}

/// Everything one frame of the picture needs.
#[derive(Clone, PartialEq)]
struct Scene {
    coils: Vec<Vec3>,
    platform: Option<Vec3>,
    /// Tension per cable at the platform (N), and the bounds that colour them.
    tensions: Option<Vec<f64>>,
    min_tension: f64,
    max_tension: f64,
    ghost: Option<Vec3>,
    /// The running challenge's target and its success radius (m): the circle students must reach.
    goal: Option<(Vec3, f64)>,
    path: Option<(Vec3, Vec3)>,
    /// The dry run's path: where the program in the editor would take the platform, move by move.
    dry_run: Vec<Vec3>,
    /// Fitted coils with the covariance of each (m²), drawn as 95 % ellipses.
    fitted: Vec<(Vec3, [[f64; 3]; 3])>,
    /// How much the ellipses are enlarged, and the words that say so.
    enlarged: f64,
    enlarged_label: String,
}

impl Scene {
    /// Corners of the drawing: the coils, the floor, the platform and the ghost, with a margin.
    fn bounds(&self, projection: Projection) -> (f64, f64, f64, f64) {
        let floor = self.coils.iter().map(|c| Vec3::new(c.x, c.y, 0.0));
        let points: Vec<(f64, f64)> = self
            .coils
            .iter()
            .copied()
            .chain(floor)
            .chain(self.platform)
            .chain(self.ghost)
            .chain(self.goal.map(|(target, _)| target))
            .chain(self.dry_run.iter().copied())
            .chain(self.fitted.iter().map(|(c, _)| *c))
            .map(|p| projection.project(&p))
            .collect();
        let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
        for (x, y) in points {
            x0 = x0.min(x);
            y0 = y0.min(y);
            x1 = x1.max(x);
            y1 = y1.max(y);
        }
        if x0 > x1 {
            return (-100.0, -100.0, 200.0, 200.0);
        }
        // Room for the labels, and for enlarged ellipses at the edges.
        let margin = if self.fitted.is_empty() {
            25.0
        } else {
            25.0 + ELLIPSE_ROOM_M * SCALE
        };
        (x0 - margin, y0 - margin, x1 - x0 + 2.0 * margin, y1 - y0 + 2.0 * margin)
    }

    /// Stroke colour of cable `i`: grey and dashed when slack, green (light load) to red (at the limit).
    fn cable_style(&self, i: usize) -> (String, bool) {
        let tension = self.tensions.as_ref().and_then(|t| t.get(i)).copied();
        match cable_load(tension, self.min_tension, self.max_tension) {
            CableLoad::Taut(load) => (format!("hsl({:.0} 75% 38%)", 120.0 * (1.0 - load)), false),
            CableLoad::Slack => ("#8a939e".into(), true),
            CableLoad::Unknown => ("#5b6470".into(), false),
        }
    }

    /// What this frame shows, for the words under the picture.
    fn facts(&self) -> Facts {
        facts(
            &self.coils,
            self.platform,
            self.tensions.as_deref(),
            (self.min_tension, self.max_tension),
            self.ghost,
            self.goal,
        )
    }
}

#[component]
pub fn PictureBlock(
    /// Called with (x, y) in metres when the top view is tapped (e.g. to pick a challenge's target).
    #[prop(optional)]
    on_top_click: Option<Callback<[f64; 2]>>,
) -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let overlay = use_context::<UncertaintyOverlay>();
    let scene = Memo::new(move |_| {
        let design = live.design();
        let platform = live.position();
        let statics = live.robot.with(|info| info.robot.statics);
        let tensions = match (&design, platform) {
            (Some(design), Some(p)) => design
                .statics(&p)
                .ok()
                .map(|report| report.tensions_n.as_slice().to_vec()),
            _ => None,
        };
        let path = live.state.with(|state| match (state.start, state.target) {
            (Some(a), Some(b)) => Some((Vec3::new(a[0], a[1], a[2]), Vec3::new(b[0], b[1], b[2]))),
            _ => None,
        });
        let fitted: Vec<(Vec3, [[f64; 3]; 3])> = overlay
            .and_then(|o| o.0.get())
            .map(|report| {
                report
                    .coils
                    .iter()
                    .copied()
                    .zip(report.coil_uncertainty.iter().map(|u| u.covariance_m2))
                    .collect()
            })
            .unwrap_or_default();
        let largest = fitted
            .iter()
            .flat_map(|(_, c)| [Projection::Top, Projection::Side].map(|p| shadow(c, p.axes(), ELLIPSOID_95).major))
            .fold(0.0, f64::max);
        let enlarged = enlargement(largest, ELLIPSE_ROOM_M);
        Scene {
            enlarged_label: t_string!(i18n, selfcal.picture_scale, factor = fixed(enlarged, 0)).to_string(),
            fitted,
            enlarged,
            coils: design.map(|d| d.coils().to_vec()).unwrap_or_default(),
            platform,
            tensions,
            min_tension: statics.min_tension_n,
            max_tension: statics.max_tension_n,
            ghost: live.ghost.get(),
            goal: live.state.with(|state| {
                state
                    .challenge
                    .as_ref()
                    .map(|c| (Vec3::new(c.target[0], c.target[1], c.target[2]), c.radius_m))
            }),
            path,
            dry_run: live.dry_run_path.get(),
        }
    });
    let words = Memo::new(move |_| scene.with(Scene::facts));
    view! {
        <Block id="picture" title=move || text(i18n, |l| td_string!(l, picture.title))>
            <div class="picture">
                <figure>
                    <RobotView scene projection=Projection::Top on_click=on_top_click />
                    <figcaption id="picture-top-caption">{text(i18n, |l| td_string!(l, picture.top))}</figcaption>
                </figure>
                <figure>
                    <RobotView scene projection=Projection::Side on_click=None />
                    <figcaption id="picture-side-caption">{text(i18n, |l| td_string!(l, picture.side))}</figcaption>
                </figure>
            </div>
            <p class="legend">
                <span class="swatch light"></span>
                {text(i18n, |l| td_string!(l, picture.legend_light))}
                <span class="swatch heavy"></span>
                {text(i18n, |l| td_string!(l, picture.legend_heavy))}
                <span class="swatch slack"></span>
                {text(i18n, |l| td_string!(l, picture.legend_slack))}
                <span class="swatch ghost"></span>
                {text(i18n, |l| td_string!(l, picture.legend_ghost))}
                <Show when=move || scene.with(|s| s.goal.is_some())>
                    <span class="swatch goal"></span>
                    {text(i18n, |l| td_string!(l, picture.legend_goal))}
                </Show>
                <Show when=move || scene.with(|s| !s.dry_run.is_empty())>
                    <span class="swatch dry-run"></span>
                    {text(i18n, |l| td_string!(l, picture.legend_dry_run))}
                </Show>
                <Show when=move || scene.with(|s| !s.fitted.is_empty())>
                    <span class="swatch ellipse"></span>
                    <span id="picture-ellipses-legend">
                        {text(i18n, |l| td_string!(l, selfcal.picture_legend))}
                        " ("
                        {move || scene.with(|s| s.enlarged_label.clone())}
                        ")"
                    </span>
                </Show>
            </p>
            <PictureWords facts=words />
        </Block>
    }
}

#[component]
fn RobotView(scene: Memo<Scene>, projection: Projection, on_click: Option<Callback<[f64; 2]>>) -> impl IntoView {
    let view_box = move || {
        let (x, y, w, h) = scene.with(|s| s.bounds(projection));
        format!("{x:.1} {y:.1} {w:.1} {h:.1}")
    };
    let (class, caption) = match projection {
        Projection::Top => ("robot-view top", "picture-top-caption"),
        Projection::Side => ("robot-view side", "picture-side-caption"),
    };
    view! {
        <svg
            class=class
            class:pickable=on_click.is_some()
            viewBox=view_box
            role="img"
            // Named by its caption, described by the words under the picture.
            aria-labelledby=caption
            aria-describedby="picture-words"
            preserveAspectRatio="xMidYMid meet"
            on:click=move |event| {
                if let Some(callback) = on_click {
                    let bounds = scene.with_untracked(|s| s.bounds(projection));
                    if let Some((x, y)) = clicked_point(&event, bounds) {
                        callback.run([x / SCALE, -y / SCALE]);
                    }
                }
            }
        >
            {move || scene.with(|s| draw(s, projection))}
        </svg>
    }
}

/// The drawing's coordinates under a click, from the view box and the element's size on screen
/// (`xMidYMid meet`: the drawing is scaled to fit and centred).
fn clicked_point(event: &leptos::ev::MouseEvent, (bx, by, bw, bh): (f64, f64, f64, f64)) -> Option<(f64, f64)> {
    #[cfg(feature = "hydrate")]
    {
        use wasm_bindgen::JsCast;
        let element = event.current_target()?.dyn_into::<web_sys::Element>().ok()?;
        let rect = element.get_bounding_client_rect();
        let scale = (rect.width() / bw).min(rect.height() / bh);
        if !(scale.is_finite() && scale > 0.0) {
            return None;
        }
        let left = rect.left() + (rect.width() - bw * scale) / 2.0;
        let top = rect.top() + (rect.height() - bh * scale) / 2.0;
        Some((
            bx + (f64::from(event.client_x()) - left) / scale,
            by + (f64::from(event.client_y()) - top) / scale,
        ))
    }
    #[cfg(not(feature = "hydrate"))]
    {
        let _ = (event, bx, by, bw, bh);
        None
    }
}

fn draw(scene: &Scene, projection: Projection) -> impl IntoView + use<> {
    let floor = (projection == Projection::Side).then(|| {
        let (x, _, w, _) = scene.bounds(projection);
        view! { <line class="floor" x1=x y1=0 x2=x + w y2=0 /> }
    });
    let tripods = scene
        .coils
        .iter()
        .enumerate()
        .map(|(i, coil)| {
            let (x, y) = projection.project(coil);
            let name = coil_name(i).to_string();
            let legs = (projection == Projection::Side).then(|| {
                view! {
                    <path class="tripod" d=format!("M{:.1} 0 L{x:.1} {y:.1} L{:.1} 0 M{x:.1} {y:.1} L{x:.1} 0", x - 15.0, x + 15.0) />
                }
            });
            view! {
                {legs}
                <circle class="coil" cx=x cy=y r="6" />
                <text class="coil-label" x=x + 9.0 y=y - 9.0>
                    {name}
                </text>
            }
        })
        .collect_view();
    let cables = scene.platform.map(|p| {
        let (px, py) = projection.project(&p);
        scene
            .coils
            .iter()
            .enumerate()
            .map(|(i, coil)| {
                let (x, y) = projection.project(coil);
                let (colour, slack) = scene.cable_style(i);
                let tension = scene.tensions.as_ref().and_then(|t| t.get(i).copied());
                view! {
                    <line
                        class="cable"
                        class:slack=slack
                        data-cable=coil_name(i).to_string()
                        x1=x
                        y1=y
                        x2=px
                        y2=py
                        stroke=colour
                    >
                        <title>{format!("{} {}", coil_name(i), tension.map(newtons).unwrap_or_default())}</title>
                    </line>
                }
            })
            .collect_view()
    });
    let path = scene.path.map(|(a, b)| {
        let (x1, y1) = projection.project(&a);
        let (x2, y2) = projection.project(&b);
        view! { <line class="path" x1=x1 y1=y1 x2=x2 y2=y2 /> }
    });
    let ghost = scene.ghost.map(|g| {
        let (gx, gy) = projection.project(&g);
        let line = scene.platform.map(|p| {
            let (px, py) = projection.project(&p);
            view! { <line class="ghost-path" x1=px y1=py x2=gx y2=gy /> }
        });
        view! {
            {line}
            <circle class="ghost" cx=gx cy=gy r="7" />
        }
    });
    let dry_run = draw_dry_run(&scene.dry_run, projection);
    // A sphere of the success radius seen from any side is a circle of that radius.
    let goal = scene.goal.map(|(target, radius)| {
        let (x, y) = projection.project(&target);
        view! {
            <circle class="goal" cx=x cy=y r=(radius * SCALE).max(4.0) />
            <path class="goal-mark" d=format!("M{} {y}h8M{x} {}v8", x - 4.0, y - 4.0) />
        }
    });
    let platform = scene.platform.map(|p| {
        let (x, y) = projection.project(&p);
        view! { <circle class="platform" cx=x cy=y r="7" /> }
    });
    let ellipses = draw_ellipses(scene, projection);
    view! {
        {floor}
        {tripods}
        {ellipses}
        {cables}
        {path}
        {ghost}
        {dry_run}
        {goal}
        {platform}
    }
}

/// The dry run's path, dashed, with each move's end numbered in the order the program would reach it.
fn draw_dry_run(path: &[Vec3], projection: Projection) -> Option<impl IntoView + use<>> {
    if path.len() < 2 {
        return None;
    }
    let points: Vec<(f64, f64)> = path.iter().map(|p| projection.project(p)).collect();
    let line = points
        .iter()
        .map(|(x, y)| format!("{x:.1},{y:.1}"))
        .collect::<Vec<_>>()
        .join(" ");
    let ends = points
        .iter()
        .enumerate()
        .skip(1)
        .map(|(i, &(x, y))| {
            view! {
                <circle class="dry-run-end" cx=format!("{x:.1}") cy=format!("{y:.1}") r="4" />
                <text class="dry-run-label" x=format!("{:.1}", x + 6.0) y=format!("{:.1}", y + 12.0)>
                    {i.to_string()}
                </text>
            }
        })
        .collect_view();
    Some(view! {
        <g class="dry-run">
            <polyline class="dry-run-path" points=line />
            {ends}
        </g>
    })
}

/// Each fitted coil: a small cross where the fit puts it, and the shadow of its 95 % ellipsoid, enlarged;
/// the enlargement is written in the view's corner.
fn draw_ellipses(scene: &Scene, projection: Projection) -> Option<impl IntoView + use<>> {
    if scene.fitted.is_empty() {
        return None;
    }
    let k = ELLIPSOID_95 * scene.enlarged * SCALE;
    let shapes = scene
        .fitted
        .iter()
        .enumerate()
        .map(|(i, (centre, covariance))| {
            let (x, y) = projection.project(centre);
            let s = shadow(covariance, projection.axes(), k);
            // Screen y grows downwards: a counter-clockwise world angle is a negative SVG rotation.
            let degrees = -s.angle_rad.to_degrees();
            let real_mm = s.major / scene.enlarged / SCALE * 1000.0;
            view! {
                <g class="fitted" data-coil=coil_name(i).to_string()>
                    <ellipse
                        class="uncertainty"
                        cx=format!("{x:.2}")
                        cy=format!("{y:.2}")
                        rx=format!("{:.2}", s.major.max(0.5))
                        ry=format!("{:.2}", s.minor.max(0.5))
                        transform=format!("rotate({degrees:.2} {x:.2} {y:.2})")
                    >
                        <title>{format!("{} ±{} mm (95 %)", coil_name(i), fixed(real_mm, 1))}</title>
                    </ellipse>
                    <path class="fitted-coil" d=format!("M{:.1} {y:.1} H{:.1} M{x:.1} {:.1} V{:.1}", x - 4.0, x + 4.0, y - 4.0, y + 4.0) />
                </g>
            }
        })
        .collect_view();
    let (x0, y0, _, h) = scene.bounds(projection);
    Some(view! {
        {shapes}
        <text class="ellipse-scale" x=x0 + 6.0 y=y0 + h - 6.0>
            {scene.enlarged_label.clone()}
        </text>
    })
}
