//! The route's legs (`Leg`) and the straight run-in that ends it on an identified
//! skid steer (`RunIn`, docs/real_vehicles.md 6).

use crate::numerics::geometry::{frame, Direction, Pose};
use crate::planning::candidate::Assessed;
use crate::planning::error::Error;
use crate::planning::obstacles::Surroundings;
use crate::planning::options::{DirectionMode, Request};
use crate::planning::planner::{plan_line, replan_turned, Plan};
use crate::planning::reference::{Continuation, Reference};
use serde::{Deserialize, Serialize};

/// The straight end of the route on an identified skid steer: its start pose (the
/// reported point's, on the goal's heading before the goal, or after it driving
/// backward), its plan, from rest there to the goal at the arrival, and the
/// turning-point offset (m) that plan is for and tracked with.
///
/// Why: a skid steer slips sideways where it turns (the Husky's reported point moved
/// 10 to 22 deg off its heading as it curved onto the goal), so its heading trails the
/// path's tangent and stops there when the time law does: on the vehicle table it came
/// to rest with z on the goal and the heading up to 9 deg off. Along a straight line it
/// hardly turns, and with z tracked on the line the heading's error decays as e^(-s / d)
/// with the distance s driven, d the controlled point's lead over the point the vehicle
/// turns about.
///
/// The point tracked there: of the reported point and the identified turning point, the
/// one farther back in the direction of travel, so that z leads both by at least l;
/// driving backward with c > 0, z leads the turning point by l + c, as it does driving
/// forward (offset min(c, 0) forward, 2 max(c, 0) backward). With a lead of l alone
/// backward, drawn pair 7 of the larger Husky table (PIC) came to rest 12 deg off the
/// line at the run-in's start and swung to 57 deg past it while z stayed within 3 cm of
/// its reference (44 mm and 12 deg off at the end; 1.0 mm and 0.06 deg with l + c). The
/// same lead forward where c < 0 (a fit of the early manoeuvres) ended drawn pair 19
/// (STC, motion capture) 14 mm off instead of 7.6 mm. The fitted c is a turning manoeuvre's
/// (the Husky's was 0.07 to 0.23 m as it moved, 0.13 to 0.23 m turning on the spot):
/// driving straight the vehicle may turn about a point nearer the reported one, and z
/// at l ahead of the fitted point, 0.07 m behind the reported one, then trails it (the
/// heading drifted by 10 deg along the run-in while z stayed within 3 mm of its line).
/// So d is between l and l + |c| (l + c backward), and the run-in RUN_IN_LENGTH (l + |c|) long.
#[derive(Clone, Debug, PartialEq)]
pub struct RunIn {
    pub from: Pose,
    pub plan: Plan,
    pub offset: f64,
}

/// The run-in's length, in l + |c| (`RunIn`): at most e^-3 of the heading's error left.
pub const RUN_IN_LENGTH: f64 = 3.0;
/// The run-in's share of the last leg's duration: the leg before it keeps at least as
/// much again, or there is no run-in.
pub const RUN_IN_SHARE: f64 = 0.2;

/// One leg of the route: the reference it runs and its candidate (a replan replaces
/// both), the pose it ends on, its planned duration tau (s), which the replans' final
/// window is a share of, the turning-point offset c (m) it was planned for (the pose
/// and goal moved c back along their headings; 0: the reported point's), and whether it
/// is the straight run-in to the goal (`RunIn`), which is not replanned as the offset
/// moves: tracked with its own offset it ends on the goal all the same.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct Leg {
    pub(crate) reference: Reference,
    pub(crate) path: Assessed,
    pub(crate) goal: Pose,
    pub(crate) tau: f64,
    pub(crate) offset: f64,
    pub(crate) run_in: bool,
}

impl Leg {
    // a clone, not a copy: `Reference` holds a time law that need not stay `Copy`
    pub(crate) fn of(plan: &Plan, goal: Pose, tau: f64, offset: f64) -> Leg {
        Leg { reference: plan.reference.clone(), path: plan.chosen, goal, tau, offset, run_in: false }
    }
}

/// The leg active at `t`: the first whose arrival is after t, the last after them all.
/// Without waypoints the one leg, with no search.
pub(crate) fn leg_at(legs: &[Leg], t: f64) -> usize {
    match legs.len() {
        1 => 0,
        n => legs.iter().position(|leg| t < leg.reference.t0 + leg.reference.tau).unwrap_or(n - 1),
    }
}

/// The last leg `leg`, replanned by `request` (from the turning point at its t0, for the
/// turning-point offset c = `offset`) continuing its running `motion`, as a plan to the run-in's
/// start, at rest there RUN_IN_SHARE of the leg's duration before its arrival, and the
/// run-in from there (`RunIn`), both in the leg's direction; `None` when the leg has
/// less than twice that time left or the run-in fails (the caller then replans the leg
/// as it is), the error when the plan to the run-in's start fails (the attempt's: the
/// plan is kept, and tried again after ERROR_SPACING). Never the full search, whose
/// milliseconds a step cannot take, and at most two warm replans a step: the run-in
/// first (`planner::plan_line`, the line at rest at both ends: the quintic), then the
/// plan to its start warm-started from the leg's path, its fallback frame `turns` on
/// (`planner::replan_turned`).
pub(crate) fn run_in(
    request: &Request,
    leg: &Leg,
    offset: f64,
    motion: &Continuation,
    among: &Surroundings,
    turns: usize,
) -> Option<Result<(Plan, RunIn), Error>> {
    let t = request.t0;
    let arrival = leg.reference.t0 + leg.reference.tau;
    let share = RUN_IN_SHARE * leg.tau;
    let begin = arrival - share;
    if begin - t < share {
        return None;
    }
    let pass = leg.path.spec.pass;
    // the point of the reported one and the turning point that is the farther back in
    // the direction of travel: the controlled point is then at least l ahead of both,
    // and backward l + c ahead of the turning point, as forward (`RunIn`)
    let tracked = match pass {
        Direction::Forward => offset.min(0.0),
        Direction::Backward => 2.0 * offset.max(0.0),
    };
    let back = frame(leg.goal.theta).0 * (pass.sign() * RUN_IN_LENGTH * (request.l + offset.abs()));
    let from = Pose::new(leg.goal.x - back.x, leg.goal.y - back.y, leg.goal.theta);
    let mut to_start = *request;
    (to_start.goal, to_start.tau) = (from.moved_back(offset), begin - t);
    to_start.options.direction_mode = forced(pass);
    let (start, goal) = (from.moved_back(tracked), leg.goal.moved_back(tracked));
    let plan = plan_line(&Request { start, goal, t0: begin, tau: share, ..to_start }, among).ok()?;
    let approach = replan_turned(&to_start, &leg.path, motion, among, turns);
    Some(approach.map(|approach| (approach, RunIn { from, plan, offset: tracked })))
}

/// Replaces leg `k` of `legs` by `plan`, which ends at the start of `run_in`, for the
/// turning-point offset `offset` (m), and the run-in after it (`RunIn`).
pub(crate) fn split(legs: &mut Vec<Leg>, k: usize, plan: &Plan, run_in: &RunIn, offset: f64) {
    let Leg { goal, tau, .. } = legs[k];
    let share = run_in.plan.reference.tau;
    legs[k] = Leg::of(plan, run_in.from, tau - share, offset);
    legs.insert(k + 1, Leg { run_in: true, ..Leg::of(&run_in.plan, goal, share, run_in.offset) });
}

/// The direction mode that keeps `direction`.
pub(crate) fn forced(direction: Direction) -> DirectionMode {
    match direction {
        Direction::Forward => DirectionMode::Forward,
        Direction::Backward => DirectionMode::Backward,
    }
}
