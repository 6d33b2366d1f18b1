/* validateGraspPhysics(): the simulation of the script in MuJoCo and the verdict. The model is generated in
   PhysicsModel.cpp, the arm's script after the close (replay and shake) planned in PhysicsMotion.cpp. */
#include "ompl_grasp/validity/PhysicsValidation.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

#include <mujoco/mujoco.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/state_spaces/IkSolver.h"
#include "ompl_grasp/validity/Mesh.h"
#include "PhysicsInternal.h"

namespace ompl_grasp
{
    namespace
    {
        using namespace physics_detail;

        constexpr double kLiftOffRise = 0.002;  // m the object must rise (off its support) to count as lifted off
        constexpr double kCameDown = 0.005;     // m the hand must have come back down for a support touch to be a hit
        // self-collision samples of the shake check's collision scene: 2 ms, and the same pairs as 10,000 on the WAM
        constexpr int kSelfCollisionSamples = 1000;

        void checkHandVector(const RobotModel &model, const Eigen::VectorXd &q, const char *field)
        {
            if (q.size() != model.handDof())
                throwError("validateGraspPhysics: ", field, ": expected ", model.handDof(),
                           " values (hand vector), got ", q.size());
            if (!q.allFinite())
                throwError("validateGraspPhysics: ", field, ": values must be finite");
            for (int k = 0; k < model.handDof(); ++k)
            {
                const RobotJoint &j = model.joints()[model.handJoints()[k]];
                if (j.type == JointType::Revolute && (q[k] < j.lower - 1e-6 || q[k] > j.upper + 1e-6))
                    throwError("validateGraspPhysics: ", field, "[", k, "] (", j.name, ") = ", q[k], " not in [",
                               j.lower, ", ", j.upper, "]");
            }
        }

        void checkArmVector(const RobotModel &model, const ArmVector &q, const char *field)
        {
            if (!q.allFinite())
                throwError("validateGraspPhysics: ", field, ": values must be finite");
            for (int i = 0; i < model.armDof(); ++i)
                if (q[i] < model.armLower()[i] - 1e-9 || q[i] > model.armUpper()[i] + 1e-9)
                    throwError("validateGraspPhysics: ", field, "[", i, "] (", model.armJointNames()[i], ") = ", q[i],
                               " not in [", model.armLower()[i], ", ", model.armUpper()[i], "]");
        }

        /** \a shape grown by about \a c (m) on every side. */
        ShapeSpec inflated(ShapeSpec shape, double c)
        {
            auto &d = shape.dimensions;
            switch (shape.type)
            {
                case ShapeType::Box:
                    for (double &v : d)
                        v += 2.0 * c;
                    break;
                case ShapeType::Sphere:
                    d[0] += c;
                    break;
                case ShapeType::Ellipsoid:
                    for (double &v : d)
                        v += c;
                    break;
                case ShapeType::Capsule:
                    d[1] += c;
                    break;
                case ShapeType::Cylinder:
                case ShapeType::Cone:
                case ShapeType::TruncatedCone:
                    d[0] += 2.0 * c;
                    for (std::size_t i = 1; i < d.size(); ++i)
                        d[i] += c;
                    break;
                case ShapeType::ConvexPolyhedron:
                {
                    // scaled about the vertices' mean so that every face plane moves out by at least c
                    const TriangleMesh hull = convexHullMesh(shape.vertices, "inflated");
                    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
                    for (const Eigen::Vector3d &v : hull.vertices)
                        mean += v;
                    mean /= static_cast<double>(hull.vertices.size());
                    double inradius = std::numeric_limits<double>::infinity();
                    for (const Eigen::Vector3i &t : hull.triangles)
                    {
                        const Eigen::Vector3d &a = hull.vertices[t[0]];
                        const Eigen::Vector3d n = (hull.vertices[t[1]] - a).cross(hull.vertices[t[2]] - a);
                        if (n.norm() > 0.0)
                            inradius = std::min(inradius, n.normalized().dot(a - mean));
                    }
                    const double s = 1.0 + c / std::max(inradius, 1e-6);
                    for (Eigen::Vector3d &v : shape.vertices)
                        v = mean + s * (v - mean);
                    break;
                }
            }
            return shape;
        }

        /** The collision scene of the shake check: the robot and the objects as simulated (with the support pad),
            every object but the target grown by \a clearance (the margin for the object's drift in the hand and
            for the simulated close, whose fingers differ from the planned ones by a few mm), the target Ignored
            (it is checked as the held object). */
        CollisionScenePtr shakeScene(const RobotModel &model, std::vector<SceneObject> objects, std::size_t target,
                                     double clearance)
        {
            const SupportPad pad = supportPad(objects, target);
            if (pad.present)
            {
                ScenePrimitive box;
                box.shape.type = ShapeType::Box;
                box.shape.dimensions = {2 * pad.halfSize.x(), 2 * pad.halfSize.y(), 2 * pad.halfSize.z()};
                box.X_WS.translation() = pad.centre;
                objects[pad.object].primitives.push_back(box);
            }
            if (clearance > 0.0)
                for (std::size_t i = 0; i < objects.size(); ++i)
                    if (i != target)
                    {
                        for (auto &p : objects[i].primitives)
                            p.shape = inflated(p.shape, clearance);
                        // a plane moves out by the clearance; a mesh keeps its surface (no offset surface is
                        // computed), so the replay's clearance is not applied to mesh obstacles
                        for (auto &pl : objects[i].planes)
                            pl.coef[3] -= clearance * pl.coef.head<3>().norm();
                    }
            CollisionSceneOptions o;
            o.objectModes[objects[target].id] = ObjectMode::Ignored;
            o.selfCollisionSamples = kSelfCollisionSamples;
            return std::make_shared<const CollisionScene>(std::make_shared<const RobotModel>(model), objects, o);
        }
    }  // namespace

    const char *toString(PhysicsOutcome outcome)
    {
        switch (outcome)
        {
            case PhysicsOutcome::Held:
                return "held";
            case PhysicsOutcome::NotLifted:
                return "not lifted";
            case PhysicsOutcome::Slipped:
                return "slipped";
            case PhysicsOutcome::HitObstacle:
                return "hit obstacle";
            case PhysicsOutcome::RobotHitObstacle:
                return "robot hit obstacle";
            case PhysicsOutcome::OutOfReach:
                return "out of reach";
            case PhysicsOutcome::Unstable:
                return "unstable";
        }
        return "unknown";
    }

    PhysicsResult validateGraspPhysics(const RobotModel &model, const std::vector<SceneObject> &objects,
                                       const std::string &target, const ArmVector &preGrasp, const ArmVector &grasp,
                                       const Eigen::VectorXd &preshape, const Eigen::VectorXd &closedHand,
                                       const PhysicsOptions &options)
    {
        return validateGraspPhysics(model, objects, target, preGrasp, grasp, preshape, closedHand, PhysicsMotion(),
                                    options);
    }

    /* One simulation of the grasp with \a options (validateGraspPhysics retries an unstable one). */
    static PhysicsResult simulateGrasp(const RobotModel &model, const std::vector<SceneObject> &objects,
                                       const std::string &target, const ArmVector &preGrasp, const ArmVector &grasp,
                                       const Eigen::VectorXd &preshape, const Eigen::VectorXd &closedHand,
                                       const PhysicsMotion &motion, const PhysicsOptions &options);

    PhysicsResult validateGraspPhysics(const RobotModel &model, const std::vector<SceneObject> &objects,
                                       const std::string &target, const ArmVector &preGrasp, const ArmVector &grasp,
                                       const Eigen::VectorXd &preshape, const Eigen::VectorXd &closedHand,
                                       const PhysicsMotion &motion, const PhysicsOptions &options)
    {
        PhysicsResult r = simulateGrasp(model, objects, target, preGrasp, grasp, preshape, closedHand, motion, options);
        // stiff contacts can blow up where a close squeezes an object out at an edge: once more at half the step
        if (r.outcome == PhysicsOutcome::Unstable)
        {
            PhysicsOptions finer = options;
            finer.timestep = 0.5 * options.timestep;
            r = simulateGrasp(model, objects, target, preGrasp, grasp, preshape, closedHand, motion, finer);
        }
        return r;
    }

    static PhysicsResult simulateGrasp(const RobotModel &model, const std::vector<SceneObject> &objects,
                                       const std::string &target, const ArmVector &preGrasp, const ArmVector &grasp,
                                       const Eigen::VectorXd &preshape, const Eigen::VectorXd &closedHand,
                                       const PhysicsMotion &motion, const PhysicsOptions &options)
    {
        checkArmVector(model, preGrasp, "preGrasp");
        checkArmVector(model, grasp, "grasp");
        checkHandVector(model, preshape, "preshape");
        checkHandVector(model, closedHand, "closedHand");
        const std::string xml = buildXml(model, objects, target, options);  // validates options, target, shapes
        std::size_t targetIndex = 0;
        const SceneObject &obj = findTarget(objects, target, targetIndex);

        PhysicsResult result;
        result.timestep = options.timestep;
        const double dt = options.timestep;
        const int nh = model.handDof();

        // ---- kinematic plan: approach (joint space), post-grasp replay or vertical lift, shake ----
        RobotData rd(model);
        forwardKinematics(model, rd, grasp, preshape);
        const Eigen::Isometry3d X_WG0 = rd.X_WL[model.graspFrame()];
        forwardKinematics(model, rd, preGrasp, preshape);
        const Eigen::Isometry3d X_WGpre = rd.X_WL[model.graspFrame()];
        ompl::RNG rng(1);  // solveIk needs one; with maxAttempts = 1 and a seed it draws nothing
        std::vector<ScriptRun> runs = replayRuns(model, rd, grasp, motion.postGrasp, options);
        if (runs.empty())
        {
            ScriptRun lift;
            lift.name = "lift";
            lift.length = options.liftHeight;
            lift.duration = options.liftDuration;
            std::string failure;
            if (!buildLine(model, rd, rng, grasp, X_WG0, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 0.0,
                           options.liftHeight, "lift", lift.path, failure))
            {
                result.outcome = PhysicsOutcome::OutOfReach;
                result.reason = failure;
                return result;
            }
            runs.push_back(std::move(lift));
        }
        const ArmVector qTop = runs.back().path.q.back();
        armForwardKinematics(model, rd, qTop);
        const double plannedRise = framePose(rd, model.graspFrame()).translation().z() - X_WG0.translation().z();
        ShakePlan shake;
        if (options.adaptShake && options.shakeAmplitude > 0.0)
        {
            ShakeScenes scenes;
            scenes.tight = shakeScene(model, objects, targetIndex, 0.0);
            scenes.padded = shakeScene(model, objects, targetIndex, options.shakeClearance);
            // the object attached as planned: at the grasp state with the planned closed hand
            auto attach = [&](const CollisionScene &scene) {
                CollisionData cd(scene);
                return attachObject(scene, cd, static_cast<int>(targetIndex), static_cast<int>(model.graspFrame()),
                                    grasp, closedHand);
            };
            scenes.tightHeld = attach(*scenes.tight);
            scenes.paddedHeld = attach(*scenes.padded);
            shake = chooseShake(model, rd, rng, qTop, &scenes, closedHand, options);
        }
        else
            shake = chooseShake(model, rd, rng, qTop, nullptr, closedHand, options);
        if (!shake.failure.empty())
        {
            result.outcome = PhysicsOutcome::OutOfReach;
            result.reason = shake.failure;
            return result;
        }
        result.shakeAxis = shake.axis;
        result.shakeAmplitude = shake.amplitude;
        result.shakeFrequency = shake.frequency;
        result.shakeNote = shake.note;
        result.postGraspRuns = static_cast<int>(runs.size());

        // ---- MuJoCo model and data, the simulated hand ----
        const ModelPtr m = compileXml(xml);
        const DataPtr dPtr(mj_makeData(m.get()));
        mjData *d = dPtr.get();
        HandDriver hand(model, m.get(), options);
        hand.prepareClose(preshape, closedHand);
        hand.limitOpening(m.get());

        // timeline (s)
        const double T0 = options.settleTime;
        const double Ta = std::max(0.3, (X_WG0.translation() - X_WGpre.translation()).norm() / options.approachSpeed);
        const double T1 = T0 + Ta;
        const double travel = hand.travelTime();
        const double T2 = T1 + travel + options.holdTime;
        std::vector<double> runStart;
        double T3 = T2;
        for (const auto &run : runs)
        {
            runStart.push_back(T3);
            T3 += run.duration;
        }
        result.postGraspDuration = T3 - T2;
        const double T3s = T3 + shake.shiftDuration;  // the shake proper starts after the move to its centre
        const double T4 = T3s + options.shakeDuration;
        const double omega = 2.0 * M_PI * shake.frequency;
        auto armAt = [&](double t) -> ArmVector {
            if (t <= T0)
                return preGrasp;
            if (t <= T1)
                return preGrasp + (grasp - preGrasp) * smooth((t - T0) / Ta);
            if (t <= T2)
                return grasp;
            if (t <= T3)
            {
                std::size_t k = runs.size() - 1;
                while (k > 0 && t < runStart[k])
                    --k;
                const ScriptRun &run = runs[k];
                return run.path.at(run.length * smooth((t - runStart[k]) / run.duration));
            }
            if (t < T3s)
                return shake.path.at(shake.centre * smooth((t - T3) / shake.shiftDuration));
            const double s = std::min(t, T4) - T3s;
            return shake.path.at(shake.centre +
                                 shake.amplitude * smooth(4.0 * shake.frequency * s) * std::sin(omega * s));
        };
        auto phaseAt = [&](double t) -> std::string {
            if (t < T0)
                return "settle";
            if (t < T1)
                return "approach";
            if (t < T2)
                return "close";
            for (std::size_t k = runs.size(); k-- > 0;)
                if (t >= runStart[k] && t < T3)
                    return runs[k].name;
            return "shake";
        };

        const int na = model.armDof();
        const ModelIndex index = indexModel(model, m.get(), objects, targetIndex);
        const std::vector<int> &armQ = index.armQ, &armV = index.armV, &bodyLink = index.bodyLink;
        const std::vector<char> &handBody = index.handBody;
        const int objBody = requireId(m.get(), mjOBJ_BODY, "object:" + target);
        const int objFree = requireId(m.get(), mjOBJ_JOINT, "object_free");
        const int gfBody = requireId(m.get(), mjOBJ_BODY, linkName(model.links()[model.graspFrame()]));
        std::map<int, std::string> staticOwner = index.owner;  // static geom id -> scene object id (and the pad)
        const SupportPad pad = supportPad(objects, targetIndex);
        if (pad.present)
            staticOwner[requireId(m.get(), mjOBJ_GEOM, pad.geomName)] = objects[pad.object].id;
        auto ownerOf = [&](int geom) -> std::string {
            const auto it = staticOwner.find(geom);
            return it != staticOwner.end() ? it->second : "world";
        };

        // characteristic points of the object in its frame O (origin, +- half extents of each primitive)
        std::vector<Eigen::Vector3d> points{Eigen::Vector3d::Zero()};
        for (const Eigen::Vector3d &p : targetExtremePoints(obj))
            points.push_back(p);

        // initial state: arm at the pre-grasp, hand at the preshape, object as in the scene
        for (int i = 0; i < na; ++i)
            d->qpos[armQ[i]] = preGrasp[i];
        for (int k = 0; k < nh; ++k)
        {
            d->qpos[hand.qAddress(k)] = preshape[k];
            d->ctrl[hand.actuator(k)] = preshape[k];
        }
        mj_forward(m.get(), d);
        {
            // the generated model must reproduce the library's kinematics (every link, hand at the preshape)
            forwardKinematics(model, rd, preGrasp, preshape);
            for (std::size_t l = 0; l < model.links().size(); ++l)
            {
                const Eigen::Isometry3d X = bodyPose(d, requireId(m.get(), mjOBJ_BODY, linkName(model.links()[l])));
                if ((X.translation() - rd.X_WL[l].translation()).norm() > 1e-6 ||
                    (X.linear() - rd.X_WL[l].linear()).norm() > 1e-6)
                    throw std::logic_error("validateGraspPhysics: MuJoCo pose of link " + model.links()[l].name +
                                           " differs from forwardKinematics");
            }
        }
        // lift the object out of any initial penetration of its support (scenes may let objects sink in)
        liftOutOfPenetration(m.get(), d, objBody, objFree, [](int b) { return b == 0; });

        // ---- simulate ----
        std::vector<mjtNum> acc(static_cast<std::size_t>(m->nv), 0.0), macc(static_cast<std::size_t>(m->nv), 0.0);
        bool referenceSet = false, liftedOff = false, retouched = false, robotHit = false;
        bool lost = false;
        std::string trouble;  // why the simulation stopped ("" while sound)
        Eigen::Isometry3d X_GOref = Eigen::Isometry3d::Identity();
        double zRef = 0.0, maxRise = 0.0, maxDrift = 0.0, eventTime = 0.0, eventDrift = 0.0;
        // m the object would be above its start if it had not moved in the hand: at the event, and the most so far
        double eventHeldRise = 0.0, maxHeldRise = 0.0;
        std::string eventId, eventPhase, driftPhase;
        int eventLink = -1;
        std::set<std::string> supports;                       // static objects the object touched before the lift
        std::set<std::pair<int, std::string>> closeContacts;  // (robot body, static object) touching in the close
        const long nSteps = static_cast<long>(std::ceil(T4 / dt - 1e-9));
        ArmVector qPrev = armAt(0.0), qCur = qPrev;
        double t = 0.0;
        long k = 0;
        for (; k <= nSteps; ++k)
        {
            t = k * dt;
            const ArmVector qNext = armAt(t + dt);
            for (int i = 0; i < na; ++i)
            {
                d->qpos[armQ[i]] = qCur[i];
                d->qvel[armV[i]] = (qCur[i] - qPrev[i]) / dt;
            }
            mj_step1(m.get(), d);

            // -- observe (state at time t) --
            const bool takeReference = !referenceSet && t >= T2 - 1e-9;
            const bool carrying = t >= T2 - 1e-9;
            int staticGeom = -1;      // a static geom touching the object
            int robotBody = -1;       // a robot body touching a static object it did not touch in the close
            std::string robotOn;
            std::set<int> handTouch;  // filled once, at the reference
            for (int c = 0; c < d->ncon; ++c)
            {
                const mjContact &con = d->contact[c];
                const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
                if (b1 != objBody && b2 != objBody)
                {
                    // robot - static contacts: allowed where they began in the close, a hit after it
                    const int staticG = b1 == 0 ? con.geom1 : (b2 == 0 ? con.geom2 : -1);
                    const int rb = b1 == 0 ? b2 : b1;
                    if (staticG < 0 || bodyLink[static_cast<std::size_t>(rb)] < 0 || t < T1)
                        continue;
                    const auto pair = std::make_pair(rb, ownerOf(staticG));
                    if (!carrying)
                        closeContacts.insert(pair);
                    else if (robotBody < 0 && !closeContacts.count(pair))
                    {
                        robotBody = rb;
                        robotOn = pair.second;
                    }
                    continue;
                }
                const int other = b1 == objBody ? con.geom2 : con.geom1;
                const int ob = m->geom_bodyid[other];
                if (ob == 0)
                {
                    if (!carrying)
                        supports.insert(ownerOf(other));
                    // report a non-support first: that is what the motion drove the object into
                    if (staticGeom < 0 || supports.count(ownerOf(staticGeom)))
                        staticGeom = other;
                }
                else if (takeReference && handBody[static_cast<std::size_t>(ob)])
                    handTouch.insert(ob);
            }
            const bool touching = staticGeom >= 0;
            const Eigen::Isometry3d X_WO = bodyPose(d, objBody);
            const Eigen::Isometry3d X_WG = bodyPose(d, gfBody);
            if (takeReference)
            {
                referenceSet = true;
                X_GOref = X_WG.inverse() * X_WO;
                zRef = X_WO.translation().z();
                result.handContacts = static_cast<int>(handTouch.size());
                result.closedHand = hand.position(d);
            }
            if (referenceSet)
            {
                const Eigen::Isometry3d X_GO = X_WG.inverse() * X_WO;
                for (const auto &p : points)
                    maxDrift = std::max(maxDrift, (X_GO * p - X_GOref * p).norm());
                if (driftPhase.empty() && maxDrift > options.maxDrift)
                    driftPhase = phaseAt(t);
                maxRise = std::max(maxRise, X_WO.translation().z() - zRef);
                if (!liftedOff && !touching && X_WO.translation().z() - zRef > kLiftOffRise)
                    liftedOff = true;
                if (robotBody >= 0)
                {
                    robotHit = true;
                    eventLink = bodyLink[static_cast<std::size_t>(robotBody)];
                    eventId = robotOn;
                }
                const double heldRise = (X_WG * X_GOref).translation().z() - zRef;
                maxHeldRise = std::max(maxHeldRise, heldRise);
                // settling: while the hand has risen no more than the allowed drift (and not come back down), a
                // drift within the limit may put the object back on its support; the drift test judges it
                const bool settling = maxDrift <= options.maxDrift && maxHeldRise <= options.maxDrift + kLiftOffRise &&
                                      maxHeldRise - heldRise <= kCameDown;
                if (robotBody < 0 && liftedOff && touching && !(settling && supports.count(ownerOf(staticGeom))))
                {
                    retouched = true;
                    eventId = ownerOf(staticGeom);
                }
                if (robotHit || retouched)
                {
                    eventTime = t;
                    eventDrift = maxDrift;
                    eventHeldRise = heldRise;
                    eventPhase = phaseAt(t);
                    break;
                }
                if (maxDrift > std::max(0.1, 5.0 * options.maxDrift))
                {
                    lost = true;
                    break;
                }
            }
            if (k == nSteps)
                break;

            // -- control --
            std::fill(acc.begin(), acc.end(), 0.0);
            for (int i = 0; i < na; ++i)
                acc[armV[i]] = (qNext[i] - 2.0 * qCur[i] + qPrev[i]) / (dt * dt);
            mj_mulM(m.get(), d, macc.data(), acc.data());
            std::fill(d->qfrc_applied, d->qfrc_applied + m->nv, 0.0);
            for (int i = 0; i < na; ++i)
                d->qfrc_applied[armV[i]] = d->qfrc_bias[armV[i]] + macc[armV[i]];
            hand.close(m.get(), d, t, t - T1);

            mj_step2(m.get(), d);
            trouble = stepTrouble(d);
            if (!trouble.empty())
                break;
            qPrev = qCur;
            qCur = qNext;
        }

        // ---- verdict ----
        result.X_WO = bodyPose(d, objBody);
        result.X_WG = bodyPose(d, gfBody);
        result.simulatedTime = t;
        result.phase = phaseAt(t);
        result.drift = maxDrift;
        result.lifted = liftedOff && maxRise >= 0.5 * std::max(plannedRise, 2.0 * kLiftOffRise);
        std::ostringstream why;
        why << std::setprecision(3);
        auto fail = [&](PhysicsOutcome outcome) -> std::ostringstream & {
            result.outcome = outcome;
            return why;
        };
        if (!trouble.empty())
            fail(PhysicsOutcome::Unstable) << trouble << " at t = " << t << " s in the " << result.phase;
        else if (robotHit)
        {
            result.obstacle = eventId;
            fail(PhysicsOutcome::RobotHitObstacle)
                << "robot hit an obstacle while holding the object (link '" << model.links()[eventLink].name
                << "' touched '" << eventId << "' at t = " << eventTime << " s in the " << eventPhase << ", drift "
                << eventDrift << " m)";
        }
        else if (!liftedOff)
            fail(PhysicsOutcome::NotLifted) << "the object never left its support: the hand did not pick it up ("
                                            << result.handContacts << " hand links touched it after the close)";
        else if (retouched && supports.count(eventId) && eventDrift <= options.maxDrift &&
                 maxHeldRise - eventHeldRise > kCameDown && eventHeldRise <= eventDrift + kLiftOffRise)
        {
            // the hand came back down and, with the drift so far, the object would touch its support: the motion
            // put it there (a slip is the object sinking in the hand while the hand rises)
            result.obstacle = eventId;
            fail(PhysicsOutcome::HitObstacle)
                << "object hit an obstacle while held (" << eventId << "): the motion brought it back down onto its "
                << "support at t = " << eventTime << " s in the " << eventPhase << " (drift " << eventDrift << " m)";
        }
        else if (retouched && supports.count(eventId))
        {
            result.obstacle = eventId;
            fail(PhysicsOutcome::Slipped) << "object slipped in the hand (drift " << eventDrift
                                          << " m): it fell back onto its support '" << eventId << "' at t = "
                                          << eventTime << " s in the " << eventPhase << " (lift started at " << T2
                                          << " s)";
        }
        else if (retouched && eventDrift <= options.maxDrift)
        {
            result.obstacle = eventId;
            fail(PhysicsOutcome::HitObstacle) << "object hit an obstacle while held (" << eventId << ") at t = "
                                              << eventTime << " s in the " << eventPhase << " (drift " << eventDrift
                                              << " m)";
        }
        else if (retouched)
        {
            result.obstacle = eventId;
            fail(PhysicsOutcome::Slipped) << "object slipped in the hand (drift " << eventDrift << " m in the "
                                          << driftPhase << ") and touched '" << eventId << "' at t = " << eventTime
                                          << " s in the " << eventPhase;
        }
        else if (lost)
            fail(PhysicsOutcome::Slipped) << "object slipped out of the hand (drift beyond "
                                          << std::max(0.1, 5.0 * options.maxDrift) << " m at t = " << t
                                          << " s in the " << result.phase << ")";
        else if (!result.lifted)
            fail(PhysicsOutcome::Slipped) << "object slipped in the hand (drift " << maxDrift << " m): it rose only "
                                          << maxRise << " m of the " << plannedRise << " m planned";
        else if (maxDrift > options.maxDrift)
            fail(PhysicsOutcome::Slipped) << "object slipped in the hand (drift " << maxDrift << " m in the "
                                          << driftPhase << ", limit " << options.maxDrift << " m)";
        result.reason = why.str();
        result.pass = result.reason.empty();
        if (result.pass)
            result.outcome = PhysicsOutcome::Held;
        return result;
    }
}  // namespace ompl_grasp
