/* ompl_grasp tools: the MuJoCo replay of one conveyor cycle (ompl_grasp_conveyor --validate-physics): the object at
   its true shape rides the moving belt, the arm follows the planned pick, carry, release and return, and the object
   counts as sorted only where it comes to rest. */
#include <algorithm>
#include <chrono>
#include <iomanip>
#include <sstream>

#include "tools/Conveyor.h"
#include "tools/Physics.h"
#include "tools/SolveClock.h"

#ifdef OMPL_GRASP_HAVE_PHYSICS
#include <ompl_grasp/validity/PhysicsReplay.h>
#endif

namespace ompl_grasp
{
    namespace tools
    {
        namespace
        {
            /** The bin whose box (its walls' outer faces, floor to rim) holds \a p, or nullptr. */
            const Bin *binHolding(const std::vector<Bin> &bins, const Eigen::Vector3d &p)
            {
                for (const Bin &b : bins)
                    if ((p.array() >= b.lower.array()).all() && (p.array() <= b.upper.array()).all())
                        return &b;
                return nullptr;
            }
        }  // namespace

        CyclePhysics replayConveyorCycle(const CycleReplay &c, const StreamObject &object, const std::vector<Bin> &bins)
        {
            if (!physicsAvailable())
                throwError(physicsUnavailableMessage());
            CyclePhysics out;
#ifdef OMPL_GRASP_HAVE_PHYSICS
            const auto wall0 = std::chrono::steady_clock::now();
            const Trajectory &pick = *c.pick, &rest = *c.rest;
            const TrajectoryPhase *close = pick.findPhase("close");
            const TrajectoryPhase *release = rest.findPhase("release");
            if (!close || !release)
                throwError("replayConveyorCycle: the pick has no close or the rest no release phase");
            const double lead = c.lead;
            const double restStart = lead + pick.duration + c.carryWait;  // simulation time of rest's t = 0
            PickPlaceScript script;
            script.arm = [&](double t) {
                const double tp = t - lead;
                if (tp <= pick.duration)
                    return pick.sample(tp);
                return t < restStart ? pick.sample(pick.duration) : rest.sample(t - restStart);
            };
            script.hand = [&](double t) {
                const double tp = t - lead;
                if (tp <= pick.duration)
                    return pick.sampleHand(tp);
                return t < restStart ? pick.sampleHand(pick.duration) : rest.sampleHand(t - restStart);
            };
            script.duration = restStart + rest.duration;
            // the phase at simulation time t, for the reasons
            auto phaseAt = [&](double t) -> std::string {
                auto in = [](const Trajectory &tr, double tt) -> std::string {
                    for (const TrajectoryPhase &ph : tr.phases)
                        if (tt >= ph.start && tt <= ph.end)
                        {
                            std::ostringstream os;
                            os << std::fixed << std::setprecision(2) << ph.name << " (" << tt - ph.start << " of "
                               << ph.end - ph.start << " s)";
                            return os.str();
                        }
                    return tt < 0.0 ? "settle" : "after " + (tr.phases.empty() ? std::string() : tr.phases.back().name);
                };
                if (t - lead <= pick.duration)
                    return in(pick, t - lead);
                return t < restStart ? std::string("wait for the carry plan") : in(rest, t - restStart);
            };
            script.closeStart = lead + close->start;
            script.closedHand = pick.sampleHand(close->end);
            script.releaseStart = restStart + release->start;
            script.releaseEnd = restStart + release->end;
            script.movingSupport = c.belt;
            script.supportVelocity = c.velocity;
            script.targetVelocity = c.velocity;
            out.traceInterval = script.traceInterval;

            // the object as it really is (not as identified), where it is when the simulation starts
            std::vector<SceneObject> objects = c.scene;
            SceneObject truth;
            truth.id = object.id;
            Eigen::Isometry3d X_WO = c.X_WO;
            X_WO.translation() -= c.velocity * lead;
            if (object.mesh.empty())
                truth.primitives.push_back(ScenePrimitive{object.shape, X_WO});
            else
                truth.meshes.push_back(
                    SceneMesh{std::make_shared<const TriangleMesh>(object.surface), X_WO, "", Eigen::Vector3d::Ones()});
            objects.push_back(truth);

            PhysicsOptions po;
            po.closeSpeed = c.model->hand().closeSpeed;  // as planned (rad/s of the proximal joints)
            const PickPlaceResult r = replayPickAndPlace(*c.model, objects, object.id, script, po);
            out.checked = true;
            out.simStart = c.pickStart - lead;
            out.lifted = r.lifted;
            out.atRest = r.atRest;
            out.drift = r.drift;
            out.hitWhileHeld = r.hitWhileHeld;
            out.robotHit = r.robotLink.empty() ? "" : r.robotLink + " on " + r.robotObstacle;
            out.finalPosition = r.X_WO.translation();
            out.simulatedTime = r.simulatedTime;
            out.trace = r.trace;
            // in a bin: its centre inside the bin's box, at rest or still touching the bin (a ball rolls on: MuJoCo
            // models no rolling friction, and the walls keep it in)
            const Bin *bin = binHolding(bins, out.finalPosition);
            const bool inBin = bin && (r.atRest || r.restingOn == bin->id);
            out.bin = inBin ? bin->id : "";
            std::ostringstream why;
            why << std::fixed << std::setprecision(3);
            if (r.unstable)
            {
                out.outcome = "unstable";
                why << r.reason;
            }
            else if (!r.lifted)
            {
                out.outcome = "not picked up";
                why << "it never rose with the hand (" << r.handContacts << " hand links touched it before the release)";
            }
            else if (inBin && !out.robotHit.empty())
            {
                out.outcome = "robot hit";
                why << "it landed in " << bin->id << " but robot link " << r.robotLink << " touched '"
                    << r.robotObstacle << "' at " << out.simStart + r.robotHitTime << " s in the "
                    << phaseAt(r.robotHitTime);
            }
            else if (inBin)
            {
                out.outcome = bin->category == object.trueCategory ? "sorted" : "misplaced";
                if (out.outcome == "misplaced")
                    why << "it came to rest in " << bin->id << ", not in bin_" << object.trueCategory;
            }
            else
            {
                out.outcome = "dropped";
                why << "it ended at (" << out.finalPosition.x() << ", " << out.finalPosition.y() << ", "
                    << out.finalPosition.z() << ")";
                if (!r.restingOn.empty())
                    why << " on '" << r.restingOn << "'";
                if (!r.atRest)
                    why << ", still moving";
                if (r.slipTime >= 0.0)
                    why << "; it slipped in the hand at " << out.simStart + r.slipTime << " s in the "
                        << phaseAt(r.slipTime) << " (drift > " << PhysicsOptions().maxDrift << " m)";
                if (!r.hitWhileHeld.empty())
                    why << "; while held it touched '" << r.hitWhileHeld << "' at " << out.simStart + r.hitTime
                        << " s in the " << phaseAt(r.hitTime) << " (drift " << r.drift << " m)";
            }
            out.reason = why.str();
            out.wallTime = secondsSince(wall0);
#else
            (void)c, (void)object, (void)bins;
#endif
            return out;
        }
    }  // namespace tools
}  // namespace ompl_grasp
