/* replayPickAndPlace(): a timed pick-and-place simulated in MuJoCo, with the target on a moving support. */
#include "ompl_grasp/validity/PhysicsReplay.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "ompl_grasp/Error.h"
#include "PhysicsInternal.h"

namespace ompl_grasp
{
    namespace
    {
        using namespace physics_detail;

        constexpr double kBeltWrap = 0.002;     // m: the moving support's geometry is reset by this much
        constexpr double kLiftOffRise = 0.002;  // m above its height at the close: off its support
        constexpr double kLiftedRise = 0.01;    // m it must rise with the hand to count as picked up
        constexpr double kRestSpeed = 0.02;     // m/s

        void checkScript(const RobotModel &model, const PickPlaceScript &s)
        {
            auto finite = [](double v) { return std::isfinite(v); };
            if (!s.arm || !s.hand)
                throwError("replayPickAndPlace: script.arm and script.hand must be set");
            if (!finite(s.duration) || !(s.duration > 0.0))
                throwError("replayPickAndPlace: script.duration must be finite and > 0, got ", s.duration);
            if (!finite(s.closeStart) || !finite(s.releaseStart) || !finite(s.releaseEnd) || s.closeStart < 0.0 ||
                !(s.releaseStart > s.closeStart) || s.releaseEnd < s.releaseStart || s.releaseEnd > s.duration)
                throwError("replayPickAndPlace: script times must satisfy 0 <= closeStart < releaseStart <= "
                           "releaseEnd <= duration, got ",
                           s.closeStart, ", ", s.releaseStart, ", ", s.releaseEnd, ", ", s.duration);
            if (!finite(s.settleTime) || s.settleTime < 0.0 || s.settleTime > 60.0)
                throwError("replayPickAndPlace: script.settleTime must be in [0, 60] s, got ", s.settleTime);
            if (!finite(s.traceInterval) || !(s.traceInterval > 0.0))
                throwError("replayPickAndPlace: script.traceInterval must be finite and > 0, got ", s.traceInterval);
            if (s.closedHand.size() != model.handDof() || !s.closedHand.allFinite())
                throwError("replayPickAndPlace: script.closedHand: expected ", model.handDof(), " finite values, got ",
                           s.closedHand.size());
            if (!s.supportVelocity.allFinite() || !s.targetVelocity.allFinite())
                throwError("replayPickAndPlace: script.supportVelocity and script.targetVelocity must be finite");
            if (s.supportVelocity.norm() > 10.0 || s.targetVelocity.norm() > 10.0)
                throwError("replayPickAndPlace: script velocities above 10 m/s are not plausible");
            if (s.movingSupport.empty() && s.supportVelocity.norm() > 0.0)
                throwError("replayPickAndPlace: script.supportVelocity given without script.movingSupport");
            for (double t : {0.0, s.closeStart, s.releaseEnd, s.duration})
            {
                const ArmVector q = s.arm(t);
                const Eigen::VectorXd h = s.hand(t);
                if (!q.allFinite() || h.size() != model.handDof() || !h.allFinite())
                    throwError("replayPickAndPlace: script.arm / script.hand at t = ", t,
                               " s: not finite or a hand vector of the wrong size (expected ", model.handDof(), ")");
            }
        }
    }  // namespace

    /* One replay with \a options (replayPickAndPlace retries an unstable one). */
    static PickPlaceResult replayOnce(const RobotModel &model, const std::vector<SceneObject> &objects,
                                      const std::string &target, const PickPlaceScript &script,
                                      const PhysicsOptions &options);

    PickPlaceResult replayPickAndPlace(const RobotModel &model, const std::vector<SceneObject> &objects,
                                       const std::string &target, const PickPlaceScript &script,
                                       const PhysicsOptions &options)
    {
        PickPlaceResult r = replayOnce(model, objects, target, script, options);
        // as validateGraspPhysics: a run the stiff contacts made unstable is repeated once at half the time step
        if (r.unstable)
        {
            PhysicsOptions finer = options;
            finer.timestep = 0.5 * options.timestep;
            r = replayOnce(model, objects, target, script, finer);
        }
        return r;
    }

    static PickPlaceResult replayOnce(const RobotModel &model, const std::vector<SceneObject> &objects,
                                      const std::string &target, const PickPlaceScript &script,
                                      const PhysicsOptions &options)
    {
        checkScript(model, script);
        ModelExtras extras;
        extras.kinematicObject = script.movingSupport;
        if (script.supportVelocity.norm() > 0.0)
            extras.kinematicAxis = script.supportVelocity.normalized();
        extras.supportPad = false;
        const std::string xml = buildXml(model, objects, target, options, extras);  // validates the rest
        std::size_t targetIndex = 0;
        const SceneObject &obj = findTarget(objects, target, targetIndex);

        const ModelPtr m = compileXml(xml);
        const DataPtr dPtr(mj_makeData(m.get()));
        mjData *d = dPtr.get();
        const double dt = options.timestep;
        const int na = model.armDof(), nh = model.handDof();
        const ModelIndex index = indexModel(model, m.get(), objects, targetIndex);
        const std::vector<int> &armQ = index.armQ, &armV = index.armV, &bodyLink = index.bodyLink;
        const std::vector<char> &handBody = index.handBody;
        HandDriver hand(model, m.get(), options);
        const int objBody = requireId(m.get(), mjOBJ_BODY, "object:" + target);
        const int objFree = requireId(m.get(), mjOBJ_JOINT, "object_free");
        const int gfBody = requireId(m.get(), mjOBJ_BODY, linkName(model.links()[model.graspFrame()]));
        int beltBody = -1, beltQ = -1, beltV = -1;
        if (!script.movingSupport.empty())
        {
            beltBody = requireId(m.get(), mjOBJ_BODY, kinematicBodyName(script.movingSupport));
            const int jid = requireId(m.get(), mjOBJ_JOINT, "kinematic_slide");
            beltQ = m->jnt_qposadr[jid];
            beltV = m->jnt_dofadr[jid];
        }
        const double beltSpeed = script.supportVelocity.norm();
        auto sceneBody = [&](int b) { return b == 0 || b == beltBody; };
        auto ownerOf = [&](int geom) -> std::string {
            const auto it = index.owner.find(geom);
            return it != index.owner.end() ? it->second : "world";
        };
        std::vector<Eigen::Vector3d> points{Eigen::Vector3d::Zero()};
        for (const Eigen::Vector3d &p : targetExtremePoints(obj))
            points.push_back(p);

        // initial state
        {
            const ArmVector q0 = script.arm(0.0);
            const Eigen::VectorXd h0 = script.hand(0.0);
            for (int i = 0; i < na; ++i)
                d->qpos[armQ[i]] = q0[i];
            for (int k = 0; k < nh; ++k)
                d->qpos[hand.qAddress(k)] = h0[k];
            hand.hold(d, h0);
            const int va = m->jnt_dofadr[objFree];
            for (int a = 0; a < 3; ++a)
                d->qvel[va + a] = script.targetVelocity[a];
            mj_forward(m.get(), d);
            // out of any initial penetration of what it stands on
            liftOutOfPenetration(m.get(), d, objBody, objFree, sceneBody);
        }

        PickPlaceResult result;
        const double T = script.duration + script.settleTime;
        const long nSteps = static_cast<long>(std::ceil(T / dt - 1e-9));
        auto armAt = [&](double t) { return script.arm(std::min(std::max(t, 0.0), script.duration)); };
        std::vector<mjtNum> acc(static_cast<std::size_t>(m->nv), 0.0), macc(static_cast<std::size_t>(m->nv), 0.0);
        ArmVector qPrev = armAt(-dt), qCur = armAt(0.0);
        bool closing = false, released = false, liftedOff = false;
        double zRef = 0.0, maxRise = 0.0, nextTrace = 0.0;
        Eigen::Isometry3d X_GOref = Eigen::Isometry3d::Identity();
        Eigen::VectorXd releaseFrom, releaseTo = script.hand(script.releaseEnd);
        std::set<std::string> supports;                       // touched before the lift-off
        std::set<std::pair<int, std::string>> allowedRobot;  // robot body - scene object touching in the close
        std::ostringstream why;
        double t = 0.0;
        for (long k = 0; k <= nSteps; ++k)
        {
            t = k * dt;
            const ArmVector qNext = armAt(t + dt);
            for (int i = 0; i < na; ++i)
            {
                d->qpos[armQ[i]] = qCur[i];
                d->qvel[armV[i]] = (qCur[i] - qPrev[i]) / dt;
            }
            if (beltQ >= 0)
            {
                d->qpos[beltQ] = std::fmod(beltSpeed * t, kBeltWrap);
                d->qvel[beltV] = beltSpeed;
            }
            mj_step1(m.get(), d);

            // -- observe --
            const bool held = t >= script.closeStart && t < script.releaseStart;
            int sceneGeom = -1;
            int handTouching = 0;
            std::set<int> handSeen;
            for (int c = 0; c < d->ncon; ++c)
            {
                const mjContact &con = d->contact[c];
                const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
                if (b1 != objBody && b2 != objBody)
                {
                    const int sg = sceneBody(b1) ? con.geom1 : (sceneBody(b2) ? con.geom2 : -1);
                    const int rb = sceneBody(b1) ? b2 : b1;
                    if (sg < 0 || bodyLink[static_cast<std::size_t>(rb)] < 0)
                        continue;
                    const auto pair = std::make_pair(rb, ownerOf(sg));
                    if (held && !liftedOff)
                        allowedRobot.insert(pair);  // the hand may touch the support while it closes
                    else if (result.robotLink.empty() && !allowedRobot.count(pair))
                    {
                        result.robotLink = model.links()[bodyLink[static_cast<std::size_t>(rb)]].name;
                        result.robotObstacle = pair.second;
                        result.robotHitTime = t;
                    }
                    continue;
                }
                const int other = b1 == objBody ? con.geom2 : con.geom1;
                const int ob = m->geom_bodyid[other];
                if (sceneBody(ob))
                {
                    if (sceneGeom < 0)
                        sceneGeom = other;
                    if (!liftedOff)
                        supports.insert(ownerOf(other));
                }
                else if (handBody[static_cast<std::size_t>(ob)] && !handSeen.count(ob))
                {
                    handSeen.insert(ob);
                    ++handTouching;
                }
            }
            const Eigen::Isometry3d X_WO = bodyPose(d, objBody);
            const Eigen::Isometry3d X_WG = bodyPose(d, gfBody);
            if (t + 1e-9 >= nextTrace)
            {
                result.trace.push_back(X_WO);
                nextTrace += script.traceInterval;
            }
            if (held)
            {
                if (!closing)
                    zRef = X_WO.translation().z();
                if (!liftedOff && sceneGeom < 0 && X_WO.translation().z() - zRef > kLiftOffRise)
                {
                    liftedOff = true;
                    X_GOref = X_WG.inverse() * X_WO;
                }
                if (liftedOff)
                {
                    maxRise = std::max(maxRise, X_WO.translation().z() - zRef);
                    const Eigen::Isometry3d X_GO = X_WG.inverse() * X_WO;
                    for (const Eigen::Vector3d &p : points)
                        result.drift = std::max(result.drift, (X_GO * p - X_GOref * p).norm());
                    if (result.slipTime < 0.0 && result.drift > options.maxDrift)
                        result.slipTime = t;
                    if (sceneGeom >= 0 && result.hitWhileHeld.empty())
                    {
                        result.hitWhileHeld = ownerOf(sceneGeom);
                        result.hitTime = t;
                    }
                }
                result.handContacts = handTouching;
            }
            if (k == nSteps)
            {
                result.restingOn = sceneGeom >= 0 ? ownerOf(sceneGeom) : "";
                const int va = m->jnt_dofadr[objFree];
                result.atRest =
                    Eigen::Vector3d(d->qvel[va], d->qvel[va + 1], d->qvel[va + 2]).norm() < kRestSpeed;
                break;
            }

            // -- control --
            std::fill(acc.begin(), acc.end(), 0.0);
            for (int i = 0; i < na; ++i)
                acc[armV[i]] = (qNext[i] - 2.0 * qCur[i] + qPrev[i]) / (dt * dt);
            mj_mulM(m.get(), d, macc.data(), acc.data());
            std::fill(d->qfrc_applied, d->qfrc_applied + m->nv, 0.0);
            for (int i = 0; i < na; ++i)
                d->qfrc_applied[armV[i]] = d->qfrc_bias[armV[i]] + macc[armV[i]];
            if (beltV >= 0)
                d->qfrc_applied[beltV] = d->qfrc_bias[beltV];
            if (t < script.closeStart)
                hand.hold(d, script.hand(t));
            else if (t < script.releaseStart)
            {
                if (!closing)
                {
                    closing = true;
                    hand.prepareClose(script.hand(script.closeStart), script.closedHand);
                    hand.limitOpening(m.get());
                }
                hand.close(m.get(), d, t, t - script.closeStart);
            }
            else if (t < script.releaseEnd)
            {
                if (!released)
                {
                    released = true;
                    releaseFrom = hand.position(d);
                    hand.restoreRanges(m.get());
                }
                const double s = (t - script.releaseStart) / std::max(script.releaseEnd - script.releaseStart, dt);
                hand.hold(d, releaseFrom + (releaseTo - releaseFrom) * std::min(s, 1.0));
            }
            else
            {
                if (!released)
                {
                    released = true;
                    hand.restoreRanges(m.get());
                }
                hand.hold(d, script.hand(t));
            }

            mj_step2(m.get(), d);
            const std::string trouble = stepTrouble(d);
            if (!trouble.empty())
            {
                result.unstable = true;
                why << trouble << " at t = " << t << " s";
                break;
            }
            qPrev = qCur;
            qCur = qNext;
        }
        result.X_WO = bodyPose(d, objBody);
        result.simulatedTime = t;
        result.lifted = liftedOff && maxRise >= kLiftedRise;
        result.reason = why.str();
        return result;
    }
}  // namespace ompl_grasp
