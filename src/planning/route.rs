//! A route through waypoints (docs/future_work.md): the run split into legs, from the
//! start to waypoint 1, ..., from the last waypoint to the goal, each planned by the
//! chosen planner from rest to rest over its own interval of time.
//!
//! Why the robot stops at every waypoint: the legs' curvatures differ where they meet,
//! so passing a waypoint with speed would make omega = kappa v jump; with the rest-to-rest
//! time law both legs are at rest there (v = omega = 0 on both sides, and the quintic's
//! zero acceleration too), so the commands stay continuous, and each leg may take the
//! motion direction its planner picks.

use crate::planning::course::Waypoint;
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
    let arrival = request.t0 + request.tau;
    let mut requests = Vec::with_capacity(waypoints.len() + 1);
    let (mut start, mut t0) = (request.start, request.t0);
    for w in waypoints {
        requests.push(Request { start, goal: w.pose, t0, tau: w.t - t0, ..*request });
        (start, t0) = (w.pose, w.t);
    }
    requests.push(Request { start, t0, tau: arrival - t0, ..*request });
    requests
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
    check_waypoints(waypoints, request.t0, request.t0 + request.tau)?;
    let requests = legs(request, waypoints);
    let count = requests.len();
    let leg = |k: usize, error| Error::Leg { leg: k + 1, legs: count, error: Box::new(error) };
    // after the first leg the robot stands on a waypoint: leave along its heading
    let planned = |k: usize, r: &Request| if k == 0 { plan(r) } else { plan_along(r) };
    requests.iter().enumerate().map(|(k, r)| planned(k, r).map_err(|e| leg(k, e))).collect()
}
