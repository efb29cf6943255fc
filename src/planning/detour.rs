//! Planning among obstacles (docs/future_work.md, Obstacles): the direct search with the
//! colliding candidates dropped, and where no candidate is free, a small search of
//! via-poses around the obstacle that blocks: legs from rest to rest, one plan each.

use crate::numerics::geometry::{n, u, wrap, Pose};
use crate::planning::course::Obstacle;
use crate::planning::error::Error;
use crate::planning::obstacles::{clearance, nearest, over, segment_clearance, Surroundings, MARGIN};
use crate::planning::options::{Options, Request, Target};
use crate::planning::planner::{plan, plan_along, plan_along_clear_of, plan_clear_of, Plan, ALONG};
use std::f64::consts::TAU;

/// Via positions on the ring around the blocking obstacle: this many, evenly spaced from
/// the start-to-goal direction (so both perpendiculars are among them). On 300 random
/// pairs with 1 to 4 obstacles about the straight line (a robot of 0.26 m), 8 found as
/// many routes as 12 or 16, sooner.
const RING_ANGLES: usize = 8;
/// The ring's radius beyond the obstacle's and the robot's: the via-pose keeps this
/// clearance from the blocker, more than the margin so that the legs can arrive
/// tangentially without grazing it (on the pairs of RING_ANGLES, a gap of MARGIN found
/// 38 routes where 1.5 and 2 MARGIN found 55).
const RING_GAP: f64 = 1.5 * MARGIN;
/// A leg shorter than this (straight, in units of l) is short: PIC and STC steer the
/// controlled point only, so at rest on a via-pose the heading drifts under d2 until the
/// integral states cancel it, and the next leg pulls it back onto the path only like
/// exp(-s / l) per metre s of path (METHOD.md 11.2). Routes with a short leg are taken
/// only where no other is found.
const MIN_LEG: f64 = 8.0;
/// After the first free route, at most this many more via-poses are tried for a shorter
/// one, and only those whose straight-line length is under the route's by more than
/// NEAR (a route within NEAR of every other via's lower bound is kept).
const MORE_VIAS: usize = 4;
const NEAR: f64 = 0.1;
/// The last leg's time is shared out as if it were this much longer (in units of l): the
/// accuracy at tau is set there, and STC (with the paper's k2) ends a leg from rest
/// within 0.5 deg only with time to spare: a leg of 1.66 m from a via-pose ended 2.8 deg
/// off in 9.1 s, 0.1 deg in 15 s. On the 40 random blocked scenarios of
/// tests/obstacles.rs (PIC and STC, before SHARP), 0, 10, 20 and 40 l left 19, 6, 6 and
/// 5 runs outside 5 mm / 0.5 deg at tau.
const FINAL_SETTLE: f64 = 40.0;
/// A leg from a via-pose whose l |kappa| peaks above this is sharp: it pivots about a
/// point within l / SHARP of the axle, which PIC and STC, steering the controlled point
/// only, follow badly. Routes with one rank last, and are refused (`UnsteadyRoute`): on
/// the 40 random blocked scenarios, 5 refuses exactly the 5 that ended outside 5 mm /
/// 0.5 deg at tau (3 refuses 6); on 120, 5 refuses 6 (1.5: 13).
const SHARP: f64 = 5.0;
/// The least clearance (m) of the robot's circle at the run's start: the path may pass
/// an obstacle there as close as the start is, and the closed loop's start transient
/// swings the axle off it (MARGIN's measurements): on the random blocked scenarios of
/// tests/obstacles.rs, starts 4 and 13 mm from an obstacle touched it by 9 and 10 mm
/// (the swing 1.3 and 2.3 cm), one 8.3 cm away kept 8.3 cm. Twice the swing seen. (At
/// the goal the tracking error is sub-mm: goals 3 and 8 mm away kept 2.9 and 7.2 mm.)
pub const START_GAP: f64 = 0.05;
/// The least difference (rad) between two headings a via position is tried with.
const TURN: f64 = 15.0 * std::f64::consts::PI / 180.0;
/// The search plans its legs on a grid of cubics' start angles at least this coarse
/// (rad; a multiple of the request's phi_step, so the request's grid holds it): about a
/// third of the candidates. The route found is planned again on the request's grid,
/// which holds every candidate of the coarse one (to the rounding of phi), so its legs
/// are free too.
const COARSE_STEP: f64 = 30.0 * std::f64::consts::PI / 180.0;
/// The most leg plans one search makes, its cost bound (a heading-exact plan among a few
/// obstacles costs about 0.4 ms): on the pairs of RING_ANGLES, 60 found the routes 100
/// did.
const MAX_LEG_PLANS: usize = 60;

/// Plans `request` among `obstacles` for a robot of `robot_radius` (m): one plan when a
/// direct candidate is free, else the legs through the via-poses found (consecutive, from
/// rest to rest: each leg's t0 is the previous leg's t0 + tau, the last arrives at the
/// request's t0 + tau). With no obstacle, `planner::plan` itself. Errors: an obstacle
/// that is not a circle or over the start or the goal, no free path (naming the
/// obstacle that blocks the best direct candidate), or the planner's own.
pub fn plan_among(request: &Request, obstacles: &[Obstacle], robot_radius: f64) -> Result<Vec<Plan>, Error> {
    let legs = legs_among(request, obstacles, robot_radius, Departure::Start)?;
    Ok(legs.into_iter().map(|(_, plan)| plan).collect())
}

/// How the robot leaves a request's start.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Departure {
    /// From the run's start: its plan is `planner::plan`'s.
    Start,
    /// At rest after a leg before (a waypoint): it leaves along its heading where a
    /// candidate can (`planner::plan_along`).
    Stop,
}

/// As `plan_among`, each leg with the pose it ends on (a via-pose, the last the
/// request's goal), the first leaving as `departure` says (the others from a via-pose
/// leave along its heading where they can); with no obstacle, `planner::plan` or
/// `plan_along`.
pub fn legs_among(
    request: &Request,
    obstacles: &[Obstacle],
    robot_radius: f64,
    departure: Departure,
) -> Result<Vec<(Pose, Plan)>, Error> {
    if obstacles.is_empty() {
        let plan = match departure {
            Departure::Start => plan(request),
            Departure::Stop => plan_along(request),
        };
        return plan.map(|p| vec![(request.goal, p)]);
    }
    if !(robot_radius.is_finite() && robot_radius >= 0.0) {
        return Err(Error::InvalidRobotRadius { radius: robot_radius });
    }
    for (index, &obstacle) in obstacles.iter().enumerate() {
        if !(obstacle.centre.is_finite() && obstacle.radius.is_finite() && obstacle.radius > 0.0) {
            return Err(Error::InvalidObstacle { index, obstacle });
        }
    }
    let over = |pose: &Pose| over(pose, obstacles, robot_radius);
    if let Some(index) = over(&request.start) {
        return Err(Error::OverStart { index, obstacle: obstacles[index] });
    }
    let near = nearest(request.start.position(), obstacles, robot_radius).filter(|n| n.1 < START_GAP);
    if let (Some((index, clearance)), Departure::Start) = (near, departure) {
        return Err(Error::NearStart { index, obstacle: obstacles[index], clearance, least: START_GAP });
    }
    if let Some(index) = over(&request.goal) {
        return Err(Error::OverGoal { index, obstacle: obstacles[index] });
    }
    let among = Surroundings { obstacles, robot_radius };
    let mut search = Search { among, start: request.start, departure, budget: MAX_LEG_PLANS };
    let blocker = match search.plan(request) {
        Ok(plan) => return Ok(vec![(request.goal, plan)]),
        Err(Error::Blocked { index, obstacle }) => (index, obstacle),
        Err(e) => return Err(e),
    };
    let route = search.detour(request, blocker.0);
    let (index, obstacle) = blocker;
    let route = route.ok_or(Error::NoFreePath { index, obstacle })?;
    if route.iter().skip(1).any(|(leg, plan)| sharp(leg, plan)) {
        return Err(Error::UnsteadyRoute { index, obstacle, pivot: request.l / SHARP });
    }
    Ok(search.retimed(request, route))
}

/// A route: the legs' requests and plans, in order.
type Route = Vec<(Request, Plan)>;

fn length(route: &Route) -> f64 {
    route.iter().map(|(_, p)| p.chosen.length).sum()
}

/// Whether a leg is short (MIN_LEG).
fn is_short(leg: &Request) -> bool {
    (leg.goal.position() - leg.start.position()).norm() < MIN_LEG * leg.l
}

/// Whether a leg's plan leaves off the heading it starts with: from a via-pose, where the
/// robot stands at rest, a start mismatch steps z_d by l times it, and the heading error
/// left is recovered only like exp(-s / l) along the leg (MIN_LEG).
fn off_heading(plan: &Plan) -> bool {
    plan.chosen.mismatch.is_some_and(|m| m >= ALONG)
}

/// Whether a leg's path bends sharper than SHARP.
fn sharp(leg: &Request, plan: &Plan) -> bool {
    plan.chosen.bends.is_some_and(|b| leg.l * b.peak_curvature > SHARP)
}

/// How a route ranks: those without a short leg or a sharp one from a via-pose first,
/// each by length (m). (A leg from a via-pose off its heading is not ranked down: on the
/// 120 random blocked scenarios of tests/obstacles.rs that found no better route, and
/// cost 4 times the leg plans on the via-pose benchmark; the search prefers the via
/// headings a leg can leave along, `through_one`.)
type Rank = (bool, f64);

fn rank(route: &Route) -> Rank {
    let weak = route.iter().enumerate().any(|(k, (leg, plan))| is_short(leg) || (k > 0 && sharp(leg, plan)));
    (weak, length(route))
}

/// The best route found so far, and how many via-poses were tried since the first.
#[derive(Default)]
struct Best {
    route: Option<Route>,
    rank: Rank,
    since: usize,
}

impl Best {
    /// What one via-pose gave: a free route or none.
    fn offer(&mut self, route: Option<Route>) {
        if self.route.is_some() {
            self.since += 1;
        }
        let Some(route) = route else { return };
        let rank = rank(&route);
        if self.route.is_none() || rank < self.rank {
            (self.route, self.rank) = (Some(route), rank);
        }
    }

    /// Whether MORE_VIAS via-poses were tried since the first route was found.
    fn is_done(&self) -> bool {
        self.since >= MORE_VIAS
    }

    /// Whether a route found ranks before, or within NEAR of, any of a via-pose with this
    /// rank's lower bound (whether its straight legs are short, its straight-line length).
    fn beats(&self, estimate: Rank) -> bool {
        self.route.is_some() && self.rank <= (estimate.0, estimate.1 * (1.0 + NEAR))
    }
}

/// One via-pose search: the obstacles, the route's start and how the robot leaves it,
/// and the leg plans it may still make.
struct Search<'a> {
    among: Surroundings<'a>,
    start: Pose,
    departure: Departure,
    budget: usize,
}

/// What the direct plan of a leg gave: `None` where it was not planned (the budget spent,
/// or not needed).
type Outcome = Option<Result<Plan, Error>>;

/// A via-pose tried: the straight-line length through it, and its two legs' requests with
/// what their direct plans gave.
struct Tried {
    estimate: Rank,
    legs: [(Request, Outcome); 2],
}

impl Search<'_> {
    /// The direct plan of a leg on the coarse grid (COARSE_STEP), while the budget lasts.
    fn leg(&mut self, request: &Request) -> Outcome {
        self.budget = self.budget.checked_sub(1)?;
        let step = request.options.phi_step;
        let options = Options { phi_step: step * (COARSE_STEP / step).round().max(1.0), ..request.options };
        Some(self.plan(&Request { options, ..*request }))
    }

    /// The direct plan of a leg: from a via-pose, where the robot stands at rest after
    /// the leg before, one that leaves along the heading where a candidate can
    /// (`planner::plan_along`: a start mismatch there steps z_d by l times it).
    fn plan(&self, leg: &Request) -> Result<Plan, Error> {
        match leg.start == self.start && self.departure == Departure::Start {
            true => plan_clear_of(leg, &self.among),
            false => plan_along_clear_of(leg, &self.among),
        }
    }

    /// A free route through one via-pose around obstacle `blocker`, or failing that
    /// through two: one of the first level's legs that was blocked detoured once more,
    /// around what blocked it.
    fn detour(&mut self, request: &Request, blocker: usize) -> Option<Route> {
        let mut tried = Vec::new();
        let mut best = Best::default();
        best.offer(self.through_one(request, blocker, Some(&mut tried)));
        if best.route.is_some() && !best.rank.0 {
            return best.route;
        }
        best.since = 0;
        for Tried { estimate, legs: [(first, before), (second, after)] } in tried {
            if best.is_done() || self.budget == 0 {
                break;
            }
            if best.beats(estimate) {
                continue;
            }
            let before = match after {
                Some(Ok(_) | Err(Error::Blocked { .. })) => before.or_else(|| self.leg(&first)),
                _ => before,
            };
            let route = match (before, after) {
                (Some(Ok(a)), Some(Err(Error::Blocked { index, .. }))) => {
                    self.through_one(&second, index, None).map(|rest| [vec![(first, a)], rest].concat())
                }
                (Some(Err(Error::Blocked { index, .. })), Some(Ok(b))) => {
                    self.through_one(&first, index, None).map(|head| [head, vec![(second, b)]].concat())
                }
                _ => None,
            };
            best.offer(route);
        }
        best.route
    }

    /// The shortest free route through one via-pose on the ring around obstacle
    /// `blocker` (`vias`), both legs planned directly, the one from the via first; each
    /// via-pose tried is recorded
    /// in `tried`. A via's straight-line length bounds its route's from below: a via
    /// that cannot beat the best route found is skipped, and the search stops MORE_VIAS
    /// after the first found.
    fn through_one(&mut self, request: &Request, blocker: usize, mut tried: Option<&mut Vec<Tried>>) -> Option<Route> {
        let mut best = Best::default();
        // the positions whose leg from the start was blocked: not tried with another heading
        let mut unreached = Vec::new();
        for (estimate, via) in self.vias(request, blocker) {
            if best.is_done() || self.budget == 0 {
                break;
            }
            if best.beats(estimate) || unreached.contains(&via.position()) {
                continue;
            }
            let (first, second) = split(request, via);
            // the leg from the via first: one that cannot leave along the via's heading
            // is worth its first leg only while no route is found
            let after = self.leg(&second);
            let before = match &after {
                Some(Ok(b)) if !off_heading(b) || best.route.is_none() => self.leg(&first),
                _ => None,
            };
            if let Some(Err(Error::Blocked { .. })) = before {
                unreached.push(via.position());
            }
            best.offer(match (&before, &after) {
                (Some(Ok(a)), Some(Ok(b))) => Some(vec![(first, a.clone()), (second, b.clone())]),
                _ => None,
            });
            if let Some(tried) = tried.as_deref_mut() {
                tried.push(Tried { estimate, legs: [(first, before), (second, after)] });
            }
        }
        best.route
    }

    /// The via-poses around obstacle `blocker`: positions on its ring (RING_ANGLES,
    /// RING_GAP) that keep MARGIN from every obstacle, each with up to three headings
    /// (those more than TURN apart, in this order): along the ring in the sense that
    /// leads towards the goal, towards the goal, and the goal's (a leg from the via-pose
    /// must leave along its heading, `rank`, and one along the goal's arrives on it
    /// nearly straight, forward or backward). Those with a short straight leg (MIN_LEG) last, and before them those
    /// whose straight legs start -> via -> goal cross an obstacle (the same routes, found
    /// 10 % sooner); each group by straight-line length, and with it the rank that
    /// bounds their routes' from below.
    fn vias(&self, request: &Request, blocker: usize) -> Vec<(Rank, Pose)> {
        let Surroundings { obstacles, robot_radius } = self.among;
        let Some(obstacle) = obstacles.get(blocker) else { return Vec::new() };
        let (start, goal) = (request.start.position(), request.goal.position());
        let ahead = goal - start;
        let ring = obstacle.radius + robot_radius + RING_GAP;
        let mut vias = Vec::with_capacity(2 * RING_ANGLES);
        for k in 0..RING_ANGLES {
            let angle = ahead.angle() + k as f64 * TAU / RING_ANGLES as f64;
            let at = obstacle.centre + u(angle) * ring;
            if clearance(at, obstacles, robot_radius) < MARGIN {
                continue;
            }
            let tangent = n(angle);
            let tangent = if tangent.dot(ahead) < 0.0 { -tangent } else { tangent };
            let (before, after) = ((at - start).norm(), (goal - at).norm());
            let short = before.min(after) < MIN_LEG * request.l;
            let straight = |a, b| segment_clearance(a, b, obstacles, robot_radius) > 0.0;
            let blocked = !(straight(start, at) && straight(at, goal));
            let key = (short, blocked, before + after);
            let mut headings: Vec<f64> = Vec::with_capacity(3);
            for heading in [tangent.angle(), (goal - at).angle(), request.goal.theta] {
                if headings.iter().all(|h| wrap(heading - h).abs() > TURN) {
                    headings.push(heading);
                    vias.push((key, Pose::new(at.x, at.y, heading)));
                }
            }
        }
        // stable: the tangent's first at each position
        vias.sort_by(|a, b| (a.0 .0, a.0 .1).cmp(&(b.0 .0, b.0 .1)).then(a.0 .2.total_cmp(&b.0 .2)));
        vias.into_iter().map(|((short, _, length), via)| ((short, length), via)).collect()
    }

    /// The route's legs with their goals, planned again on the request's grid (the
    /// search's were coarse), the time shared out in proportion to the legs' lengths,
    /// the last's with FINAL_SETTLE more (the legs before it at equal mean speeds, so
    /// equal peaks, the last slower); at the search's times when that fails (a
    /// limit that the new time breaks), and as found when that fails too. With tau = 0
    /// (the shaped law's "as early as the limits allow") every leg arrives as early as
    /// it can, each starting when the one before arrives (a path does not depend on its
    /// t0).
    fn retimed(&mut self, request: &Request, route: Route) -> Vec<(Pose, Plan)> {
        let last = route.len() - 1;
        let weight = |k: usize| route[k].1.chosen.length + if k == last { FINAL_SETTLE * request.l } else { 0.0 };
        let total: f64 = (0..route.len()).map(weight).sum();
        let end = request.t0 + request.tau;
        let shared = |k: usize, t0: f64| match k + 1 == route.len() {
            true => end - t0,
            false => request.tau * weight(k) / total,
        };
        let found = |k: usize, _| route[k].0.tau;
        let replanned = |tau: &dyn Fn(usize, f64) -> f64| {
            let mut t0 = request.t0;
            let mut legs = Vec::with_capacity(route.len());
            for (k, (leg, _)) in route.iter().enumerate() {
                let tau = if request.tau == 0.0 { 0.0 } else { tau(k, t0) };
                let plan = self.plan(&Request { t0, tau, ..*leg }).ok()?;
                t0 += plan.reference.tau;
                legs.push((leg.goal, plan));
            }
            Some(legs)
        };
        replanned(&shared).or_else(|| replanned(&found)).unwrap_or_else(|| {
            // as found, each leg starting when the one before arrives (tau = 0)
            let mut t0 = request.t0;
            let chained = |(leg, mut plan): (Request, Plan)| {
                plan.reference.t0 = t0;
                t0 += plan.reference.tau;
                (leg.goal, plan)
            };
            route.into_iter().map(chained).collect()
        })
    }
}

/// The two legs of `request` through `via`, the time split in proportion to their
/// straight lengths; the first ends with the axle centre on the via position (the next
/// leg starts from that pose).
fn split(request: &Request, via: Pose) -> (Request, Request) {
    let (start, goal, at) = (request.start.position(), request.goal.position(), via.position());
    let (before, after) = ((at - start).norm(), (goal - at).norm());
    let tau = request.tau * before / (before + after);
    let mut options = request.options;
    options.target = Target::Axle;
    let first = Request { goal: via, tau, options, ..*request };
    let second = Request { start: via, t0: request.t0 + tau, tau: request.tau - tau, ..*request };
    (first, second)
}
