/* ompl_grasp tools: a conveyor run as one animated PlanRecord (conveyorAnimation(); ompl_grasp_conveyor --html). */
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "tools/Conveyor.h"

namespace ompl_grasp
{
    namespace tools
    {
        namespace
        {
            /** Below this height (m) a part of the animation is hidden (HtmlReport's page does not draw it). */
            constexpr double kHiddenZ = -100.0;

            Eigen::Isometry3d hidden()
            {
                Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
                X.translation().z() = kHiddenZ;
                return X;
            }

            /** The shape drawn for a stream object (frame O): its primitive, or a mesh's convex hull (its bounding
                box when the mesh has too many vertices). */
            ShapeSpec drawnShape(const StreamObject &o)
            {
                if (o.mesh.empty())
                    return o.shape;
                if (o.surface.vertices.size() >= 4 && o.surface.vertices.size() <= kMaxPolyhedronVertices)
                {
                    ShapeSpec hull(ShapeType::ConvexPolyhedron, {});
                    hull.vertices = o.surface.vertices;
                    return hull;
                }
                return ShapeSpec(ShapeType::Box, o.shape.dimensions);
            }

            /** The robot (arm, hand) at run-clock time \a t: in a cycle's motion, else at rest where the last cycle
                before \a t ended (the ready pose before the first, or over a bin with the direct cycle). */
            void robotAt(const ConveyorReport &r, double t, ArmVector &q, Eigen::VectorXd &hand)
            {
                q = r.ready;
                hand = r.travelHand;
                for (const ObjectRecord &o : r.objects)
                {
                    const CycleMotion &m = o.motion;
                    if (!m.kept)
                        continue;
                    if (t < m.pickStart)
                        return;
                    const double restStart = m.pickStart + m.pick.duration + m.carryWait;
                    if (t <= m.pickStart + m.pick.duration)
                        q = m.pick.sample(t - m.pickStart), hand = m.pick.sampleHand(t - m.pickStart);
                    else if (t < restStart)
                        q = m.pick.sample(m.pick.duration), hand = m.pick.sampleHand(m.pick.duration);
                    else
                        q = m.rest.sample(t - restStart), hand = m.rest.sampleHand(t - restStart);  // clamps at its end
                    if (t <= restStart + m.rest.duration)
                        return;
                }
            }
        }  // namespace

        PlanRecord conveyorAnimation(const ConveyorReport &r, double frameInterval)
        {
            if (!r.robotScene)
                throwError("conveyorAnimation: the run planned nothing (no robot to draw)");
            if (!(frameInterval > 0.0) || !std::isfinite(frameInterval))
                throwError("conveyorAnimation: frameInterval must be finite and > 0, got ", frameInterval);
            for (const ObjectRecord &o : r.objects)
                if (o.picked && !o.motion.kept)
                    throwError("conveyorAnimation: the run did not keep its trajectories (ConveyorOptions::keepMotion)");
            const RobotModel &model = *r.robotScene->robot();
            const auto &geoms = r.robotScene->robotGeometries();
            PlanRecord rec;
            rec.robot = r.robot;
            rec.scene = r.scene;
            rec.planner = r.planner;
            rec.seed = r.seed;
            rec.objects = r.cell;
            rec.armJointNames = model.armJointNames();
            rec.executionDuration = r.duration;
            // the side panel: the run's figures and one row per object
            rec.panelTitle = "ompl_grasp conveyor";
            auto fixed = [](double v, int digits) {
                std::ostringstream os;
                os << std::fixed << std::setprecision(digits) << v;
                return os.str();
            };
            rec.reason = "sorted " + std::to_string(r.sorted) + " of " + std::to_string(r.attempted) +
                         (r.physics ? " (MuJoCo)" : "");
            rec.success = r.sorted == r.attempted;
            rec.panelRows = {{"robot", r.robot},
                             {"scene", r.scene},
                             {"planner", r.planner},
                             {"seed", std::to_string(r.seed)},
                             {"belt speed", fixed(r.beltSpeed, 3) + " m/s"},
                             {"attempted / picked / sorted", std::to_string(r.attempted) + " / " +
                                                                 std::to_string(r.picked) + " / " +
                                                                 std::to_string(r.sorted)},
                             {"sorted counted by", r.physics ? "MuJoCo replay (at rest in the right bin)"
                                                             : "release over the right bin (no physics)"},
                             {"cycle time mean", fixed(r.cycleTimeMean, 2) + " s"},
                             {"picks per minute", fixed(r.picksPerMinute, 2)},
                             {"belt time", fixed(r.duration, 2) + " s"}};
            for (const ObjectRecord &o : r.objects)
            {
                std::string v = o.object.trueCategory + (o.object.mesh.empty() ? "" : " (" + o.object.mesh + ")") +
                                ": " + (o.physics.checked ? o.physics.outcome : o.outcome);
                if (o.picked)
                    v += ", grasped at " + fixed(o.graspTime, 1) + " s";
                const std::string &why = o.physics.checked && !o.physics.reason.empty() ? o.physics.reason : o.reason;
                if (!why.empty())
                    v += " (" + why + ")";
                rec.panelRows.emplace_back(o.object.id, v);
            }

            const double speed = r.velocity.norm();
            const Eigen::Vector3d dir = speed > 0.0 ? Eigen::Vector3d(r.velocity / speed) : Eigen::Vector3d::UnitX();
            // the object along the belt at time t (hidden before it enters and after it leaves the belt)
            auto onBelt = [&](const ObjectRecord &o, double t) {
                const double s = speed * (t - o.object.entryTime);
                if (s < 0.0 || s > r.beltEnd)
                    return hidden();
                Eigen::Isometry3d X = o.X_WOentry;
                X.translation() += dir * s;
                return X;
            };
            RobotData rd(model);
            auto objectAt = [&](const ObjectRecord &o, double t) -> Eigen::Isometry3d {
                const CycleMotion &m = o.motion;
                if (!o.picked || !m.kept)
                    return onBelt(o, t);
                const CyclePhysics &p = o.physics;
                if (p.checked && !p.trace.empty() && t >= p.simStart)
                {
                    const auto k = static_cast<std::size_t>((t - p.simStart) / p.traceInterval);
                    return p.trace[std::min(k, p.trace.size() - 1)];
                }
                if (t < m.graspTime)
                    return onBelt(o, t);
                if (t <= m.releaseEnd)
                {
                    ArmVector q;
                    Eigen::VectorXd hand;
                    robotAt(r, t, q, hand);
                    forwardKinematics(model, rd, q, hand);
                    return framePose(rd, model.graspFrame()) * m.X_GO;
                }
                return m.X_WOplaced;
            };

            // parts: the robot's collision geometry, then the stream's objects
            for (const RobotGeometry &g : geoms)
            {
                LinkTrack l;
                l.link = model.links()[g.link].name;
                l.shape = g.shape;
                rec.links.push_back(l);
            }
            for (const ObjectRecord &o : r.objects)
            {
                LinkTrack l;
                l.link = "object:" + o.object.id + " (" + o.object.trueCategory + ")";
                l.shape = drawnShape(o.object);
                rec.links.push_back(l);
            }
            const auto frames = static_cast<std::size_t>(std::ceil(r.duration / frameInterval)) + 1;
            ArmVector q;
            Eigen::VectorXd hand;
            for (std::size_t f = 0; f < frames; ++f)
            {
                const double t = std::min(r.duration, static_cast<double>(f) * frameInterval);
                robotAt(r, t, q, hand);
                TrajectoryPoint pt;
                pt.t = t;
                pt.q = q;
                pt.hand = hand;
                rec.trajectory.points.push_back(pt);
                forwardKinematics(model, rd, q, hand);
                for (std::size_t g = 0; g < geoms.size(); ++g)
                    rec.links[g].X_WS.push_back(rd.X_WL[geoms[g].link] * geoms[g].X_LS);
                for (std::size_t k = 0; k < r.objects.size(); ++k)
                    rec.links[geoms.size() + k].X_WS.push_back(objectAt(r.objects[k], t));
            }
            rec.trajectory.dt = frameInterval;
            rec.trajectory.duration = r.duration;
            // phase labels: which object the arm works on, and the object's outcome
            for (const ObjectRecord &o : r.objects)
            {
                if (!o.picked || !o.motion.kept)
                    continue;
                TrajectoryPhase ph;
                ph.name = o.object.id + " (" + o.object.trueCategory + "): " +
                          (o.physics.checked ? o.physics.outcome + " in physics" : o.outcome);
                ph.start = o.cycleStart;
                ph.end = o.cycleEnd;
                rec.trajectory.phases.push_back(ph);
            }
            return rec;
        }
    }  // namespace tools
}  // namespace ompl_grasp
