//! Planning among obstacles (docs/future_work.md, Obstacles): the direct search with the
//! colliding candidates dropped, and where no candidate is free, a small search of
//! via-poses around the obstacle that blocks: legs from rest to rest, one plan each.

use crate::numerics::geometry::{n, u, Pose};
use crate::planning::course::Obstacle;
use crate::planning::error::Error;
use crate::planning::obstacles::{clearance, nearest, Surroundings, MARGIN};
use crate::planning::options::{Request, Target};
use crate::planning::planner::{plan, plan_clear_of, Plan};
use std::f64::consts::TAU;

/// Via positions on the ring around the blocking obstacle: this many, evenly spaced from
/// the start-to-goal direction (so both perpendiculars are among them).
const RING_ANGLES: usize = 12;
/// The ring's radius beyond the obstacle's and the robot's: the via-pose keeps this
/// clearance from the blocker, more than the margin so that the legs can arrive
/// tangentially without grazing it.
const RING_GAP: f64 = 1.5 * MARGIN;
/// Levels of the search: a leg of a one-via detour that is blocked may get a via-pose of
/// its own, once.
const LEVELS: usize = 2;
/// The most leg plans one search makes (its cost bound: a plan among 5 obstacles costs
/// about 0.1 ms).
const MAX_LEG_PLANS: usize = 400;

/// Plans `request` among `obstacles` for a robot of `robot_radius` (m): one plan when a
/// direct candidate is free, else the legs through the via-poses found (consecutive, from
/// rest to rest: each leg's t0 is the previous leg's t0 + tau, the last arrives at the
/// request's t0 + tau). With no obstacle, `planner::plan` itself. Errors: an obstacle
/// that is not a circle or over the start or the goal, no free path (naming the
/// obstacle that blocks the best direct candidate), or the planner's own.
pub fn plan_among(request: &Request, obstacles: &[Obstacle], robot_radius: f64) -> Result<Vec<Plan>, Error> {
    if obstacles.is_empty() {
        return plan(request).map(|p| vec![p]);
    }
    if !(robot_radius.is_finite() && robot_radius >= 0.0) {
        return Err(Error::InvalidRobotRadius { radius: robot_radius });
    }
    for (index, &obstacle) in obstacles.iter().enumerate() {
        if !(obstacle.centre.is_finite() && obstacle.radius.is_finite() && obstacle.radius > 0.0) {
            return Err(Error::InvalidObstacle { index, obstacle });
        }
    }
    let over = |pose: &Pose| nearest(pose.position(), obstacles, robot_radius).filter(|n| n.1 <= 0.0).map(|n| n.0);
    if let Some(index) = over(&request.start) {
        return Err(Error::OverStart { index, obstacle: obstacles[index] });
    }
    if let Some(index) = over(&request.goal) {
        return Err(Error::OverGoal { index, obstacle: obstacles[index] });
    }
    let mut search = Search { among: Surroundings { obstacles, robot_radius }, budget: MAX_LEG_PLANS };
    let blocker = match plan_clear_of(request, &search.among) {
        Ok(plan) => return Ok(vec![plan]),
        Err(Error::Blocked { index, obstacle }) => (index, obstacle),
        Err(e) => return Err(e),
    };
    let route = (1..=LEVELS).find_map(|levels| search.detour(request, blocker.0, levels));
    let route = route.ok_or(Error::NoFreePath { index: blocker.0, obstacle: blocker.1 })?;
    Ok(search.retimed(request, route))
}

/// A route: the legs' requests and plans, in order.
type Route = Vec<(Request, Plan)>;

fn length(route: &Route) -> f64 {
    route.iter().map(|(_, p)| p.chosen.length).sum()
}

/// One via-pose search: the obstacles, and the leg plans it may still make.
struct Search<'a> {
    among: Surroundings<'a>,
    budget: usize,
}

impl Search<'_> {
    /// The leg's direct plan, or with `levels` left, a detour around what blocks it;
    /// `None` also once the budget is spent.
    fn route(&mut self, request: &Request, levels: usize) -> Option<Route> {
        self.budget = self.budget.checked_sub(1)?;
        match plan_clear_of(request, &self.among) {
            Ok(plan) => Some(vec![(*request, plan)]),
            Err(Error::Blocked { index, .. }) if levels > 0 => self.detour(request, index, levels),
            Err(_) => None,
        }
    }

    /// The shortest free route through a via-pose on the ring around obstacle `blocker`,
    /// each half planned directly or (with `levels` > 1) detoured once more. Vias are
    /// tried in the order of their straight-line length, which bounds a route's from
    /// below: the search stops at the first via that cannot beat the best route found.
    fn detour(&mut self, request: &Request, blocker: usize, levels: usize) -> Option<Route> {
        let mut best: Option<(f64, Route)> = None;
        for (estimate, via) in self.vias(request, blocker) {
            if best.as_ref().is_some_and(|(shortest, _)| estimate >= *shortest) || self.budget == 0 {
                break;
            }
            let (first, second) = split(request, via);
            let Some(mut route) = self.route(&first, levels - 1) else { continue };
            let Some(rest) = self.route(&second, levels - 1) else { continue };
            route.extend(rest);
            let total = length(&route);
            if best.as_ref().is_none_or(|(shortest, _)| total < *shortest) {
                best = Some((total, route));
            }
        }
        best.map(|(_, route)| route)
    }

    /// The via-poses around obstacle `blocker`, by straight-line length start -> via ->
    /// goal: positions on its ring (RING_ANGLES, RING_GAP) that keep MARGIN from every
    /// obstacle, each with two headings: tangent to the ring in the sense that leads
    /// towards the goal, and along the start-to-goal direction.
    fn vias(&self, request: &Request, blocker: usize) -> Vec<(f64, Pose)> {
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
            let estimate = (at - start).norm() + (goal - at).norm();
            for heading in [tangent.angle(), ahead.angle()] {
                vias.push((estimate, Pose::new(at.x, at.y, heading)));
            }
        }
        vias.sort_by(|a, b| a.0.total_cmp(&b.0));
        vias
    }

    /// The route with the time shared out in proportion to the legs' lengths (equal
    /// mean speeds), each leg replanned for its new time; the route as found when a
    /// replan fails (a limit that the new time breaks).
    fn retimed(&mut self, request: &Request, route: Route) -> Vec<Plan> {
        let total = length(&route);
        let end = request.t0 + request.tau;
        let mut t0 = request.t0;
        let mut legs = Vec::with_capacity(route.len());
        for (k, (leg, plan)) in route.iter().enumerate() {
            let tau = if k + 1 == route.len() { end - t0 } else { request.tau * plan.chosen.length / total };
            let retimed = Request { t0, tau, ..*leg };
            match plan_clear_of(&retimed, &self.among) {
                Ok(plan) => legs.push(plan),
                Err(_) => return route.into_iter().map(|(_, plan)| plan).collect(),
            }
            t0 += tau;
        }
        legs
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
