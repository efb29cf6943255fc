//! A route through waypoints (docs/future_work.md): the run split into legs, from the
//! start to waypoint 1, ..., from the last waypoint to the goal, each planned by the
//! chosen planner from rest to rest over its own interval of time.
//!
//! Why the robot stops at every waypoint: the legs' curvatures differ where they meet,
//! so passing a waypoint with speed would make omega = kappa v jump; with the rest-to-rest
//! time law both legs are at rest there (v = omega = 0 on both sides, and the quintic's
//! zero acceleration too), so the commands stay continuous, and each leg may take the
//! motion direction its planner picks.

use crate::numerics::geometry::Pose;
use crate::planning::course::{Course, Waypoint};
use crate::planning::detour::{legs_among, Departure};
use crate::planning::error::{Error, Fault};
use crate::planning::options::Request;
use crate::planning::planner::{plan, plan_along, Plan};

/// Why a waypoint (numbered from 1 in `waypoints`) cannot start a leg of a run from
/// `t0` to `arrival` (s), if it cannot.
fn fault(waypoints: &[Waypoint], k: usize, t0: f64, arrival: f64) -> Option<Fault> {
    let Waypoint { pose, t } = waypoints[k];
    let previous = k.checked_sub(1).map(|j| waypoints[j].t);
    if ![pose.x, pose.y, pose.theta, t].iter().all(|v| v.is_finite()) {
        Some(Fault::NotFinite)
    } else if t <= t0 {
        Some(Fault::NotAfterStart { t0 })
    } else if let Some(previous) = previous.filter(|&p| t <= p) {
        Some(Fault::NotIncreasing { previous })
    } else if t >= arrival {
        Some(Fault::NotBeforeArrival { arrival })
    } else {
        None
    }
}

/// Checks that the waypoints' poses and times are finite and their times increase
/// strictly between the start time `t0` and the arrival (s), naming the first that does not.
pub fn check_waypoints(waypoints: &[Waypoint], t0: f64, arrival: f64) -> Result<(), Error> {
    (0..waypoints.len()).try_for_each(|k| match fault(waypoints, k, t0, arrival) {
        Some(fault) => Err(Error::Waypoint { index: k + 1, t: waypoints[k].t, fault }),
        None => Ok(()),
    })
}

/// The requests of the legs of `request` through `waypoints` (checked by
/// `check_waypoints`): each from the previous waypoint's pose and time (the first from the
/// request's start and t0) to the next waypoint's, the last to the request's goal at its
/// arrival t0 + tau.
pub fn legs(request: &Request, waypoints: &[Waypoint]) -> Vec<Request> {
    let arrival = arrival(request);
    let mut requests = Vec::with_capacity(waypoints.len() + 1);
    let (mut start, mut t0) = (request.start, request.t0);
    for w in waypoints {
        requests.push(Request { start, goal: w.pose, t0, tau: w.t - t0, ..*request });
        (start, t0) = (w.pose, w.t);
    }
    // tau = 0, the shaped law's "as early as the limits allow", holds for the last leg
    let tau = if request.tau == 0.0 { 0.0 } else { arrival - t0 };
    requests.push(Request { start, t0, tau, ..*request });
    requests
}

/// The request's arrival (s): t0 + tau, or with tau = 0 (the shaped law's earliest)
/// open: the last leg arrives as early as the limits allow after the last waypoint.
fn arrival(request: &Request) -> f64 {
    if request.tau == 0.0 {
        f64::INFINITY
    } else {
        request.t0 + request.tau
    }
}

/// Plans the route of `request` through `waypoints`: one plan per leg, in order, those
/// from a waypoint leaving along its heading when they can (`planner::plan_along`). Without
/// waypoints the one plan of `planner::plan`, with its errors as they are; with them, a
/// waypoint that cannot start a leg (`check_waypoints`) or a leg no plan fits is the
/// error, naming it.
pub fn plan_route(request: &Request, waypoints: &[Waypoint]) -> Result<Vec<Plan>, Error> {
    if waypoints.is_empty() {
        return Ok(vec![plan(request)?]);
    }
    check_waypoints(waypoints, request.t0, arrival(request))?;
    let requests = legs(request, waypoints);
    let count = requests.len();
    let leg = |k: usize, error| Error::Leg { leg: k + 1, legs: count, error: Box::new(error) };
    // after the first leg the robot stands on a waypoint: leave along its heading
    let planned = |k: usize, r: &Request| if k == 0 { plan(r) } else { plan_along(r) };
    requests.iter().enumerate().map(|(k, r)| planned(k, r).map_err(|e| leg(k, e))).collect()
}

/// Plans the route of `request` through `course`: its waypoints' legs (`plan_route`),
/// each planned among the course's obstacles (`detour::legs_among`), which may split a
/// leg at via-poses; every leg with the pose it ends on (a waypoint, a via-pose, the
/// goal). Without obstacles, `plan_route` itself; with them, a leg that fails is named
/// as `plan_route` names it.
pub fn plan_course(request: &Request, course: &Course) -> Result<Vec<(Pose, Plan)>, Error> {
    let Course { waypoints, obstacles, robot_radius } = course;
    if obstacles.is_empty() {
        let plans = plan_route(request, waypoints)?;
        let goals = waypoints.iter().map(|w| w.pose).chain([request.goal]);
        return Ok(goals.zip(plans).collect());
    }
    if waypoints.is_empty() {
        return legs_among(request, obstacles, *robot_radius, Departure::Start);
    }
    check_waypoints(waypoints, request.t0, arrival(request))?;
    let requests = legs(request, waypoints);
    let count = requests.len();
    let mut planned = Vec::with_capacity(count);
    for (k, r) in requests.iter().enumerate() {
        let departure = if k == 0 { Departure::Start } else { Departure::Stop };
        let leg = legs_among(r, obstacles, *robot_radius, departure);
        planned.extend(leg.map_err(|e| Error::Leg { leg: k + 1, legs: count, error: Box::new(e) })?);
    }
    Ok(planned)
}
