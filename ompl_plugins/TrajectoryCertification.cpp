#include "ompl_grasp/ompl_plugins/TrajectoryCertification.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/validity/AttachedObject.h"

namespace ompl_grasp
{
    void TrajectoryCertifyOptions::validate() const
    {
        certify.validate();
        if (!(resolution > 0.0) || !std::isfinite(resolution))
            throwError("TrajectoryCertifyOptions.resolution must be finite and > 0 (s), got ", resolution);
        if (!(supportRelease >= 0.0) || !std::isfinite(supportRelease))
            throwError("TrajectoryCertifyOptions.supportRelease must be finite and >= 0 (m), got ", supportRelease);
    }

    namespace
    {
        /** An upper bound (m) of the distance of any robot point (and of the held object) from any joint axis: twice
            the chain's length (every joint origin and every point lie within it of the root) plus the largest
            geometry radius and the held object's radius. */
        double reachBound(const RobotModel &model, const CollisionScene &scene, double objectRadius)
        {
            double chain = 0.0;
            for (const RobotJoint &j : model.joints())
                chain += j.X_PJ.translation().norm();
            double radius = objectRadius;
            for (const RobotGeometry &g : scene.robotGeometries())
                radius = std::max(radius, g.radius + g.X_LS.translation().norm());
            return 2.0 * (chain + radius);
        }

        enum class Carry
        {
            None,    ///< transfer, preshape, approach: the whole scene
            Close,   ///< the hand may touch the target
            Held     ///< the target attached to the hand
        };

        Carry carryOf(const std::string &phase)
        {
            if (phase == "close")
                return Carry::Close;
            if (phase == "lift" || phase == "retreat" || phase == "raise")
                return Carry::Held;
            return Carry::None;
        }
    }  // namespace

    TrajectoryCertificate certifyTrajectory(const GraspProblem &problem, const GraspResult &grasp,
                                            const Trajectory &trajectory, const TrajectoryCertifyOptions &options)
    {
        options.validate();
        const auto t0 = std::chrono::steady_clock::now();
        TrajectoryCertificate out;
        if (trajectory.points.empty())
            throwError("certifyTrajectory: the trajectory has no points");
        const RobotModel &model = *problem.robotModel();
        const CollisionScenePtr &scene = problem.collisionScene();
        const std::string &target = problem.config().target;
        const SceneObject &object = scene->objects()[scene->objectIndex(target)];
        requirePrimitiveTarget(object, "certifyTrajectory");  // the held object is carried as its primitives
        const double objectRadius =
            object.primitives.empty() ? 0.0 : boundingRadius(object.primitives[0].shape);

        // the sampling bound: max_j |acc_j| over the pieces, dt^2 / 8, times the reach from each axis
        ArmVector acc = ArmVector::Zero();
        for (const TrajectoryPiece &p : trajectory.pieces)
            acc = acc.cwiseMax(p.acc.cwiseAbs());
        const double dt = options.resolution;
        out.margin = reachBound(model, *scene, objectRadius) * acc.sum() * dt * dt / 8.0;
        CertifyOptions co = options.certify;
        co.safetyMargin += out.margin;

        const auto si = problem.spaceInformation();
        const Eigen::VectorXd &travel = problem.validityChecker()->handConfiguration();
        CertifiedMotionValidator free(si, scene, travel, co);
        CertifiedMotionValidator closing(si, scene->withObjectMode(target, ObjectMode::HandAllowed), travel, co);
        const auto heldScene = scene->withObjectMode(target, ObjectMode::Ignored);
        CertifiedMotionValidator robotHeld(si, heldScene, travel, co);  // robot only, target ignored
        // the held object: fixed in the grasp frame's link as it is at the grasp state
        CollisionData cd(*heldScene);
        const int graspLink = static_cast<int>(model.graspFrame());
        const AttachedObject held = attachObject(*heldScene, cd, heldScene->objectIndex(target), graspLink,
                                                 grasp.graspState, grasp.handJoints);
        std::shared_ptr<const CollisionScene> noSupports = heldScene;
        for (int s : held.supports)
            noSupports = noSupports->withObjectMode(scene->objects()[s].id, ObjectMode::Ignored);
        CertifiedMotionValidator carried(si, heldScene, travel, co), carriedOff(si, noSupports, travel, co);
        const std::string &linkName = model.links()[graspLink].name;
        for (std::size_t k = 0; k < held.geometries.size() && k < object.primitives.size(); ++k)
        {
            carried.attachObject(linkName, object.primitives[k].shape, held.X_LS[k]);
            carriedOff.attachObject(linkName, object.primitives[k].shape, held.X_LS[k]);
        }
        RobotData rd(model);
        armForwardKinematics(model, rd, grasp.graspState);
        const double zGrasp = framePose(rd, model.graspFrame()).translation().z();

        for (const TrajectoryPhase &phase : trajectory.phases)
        {
            const double T = phase.end - phase.start;
            const int n = std::max(1, static_cast<int>(std::ceil(T / dt - 1e-9)));
            if (!(T > 0.0))
                continue;
            const Carry carry = carryOf(phase.name);
            ArmVector qa = trajectory.sample(phase.start);
            Eigen::VectorXd ha = trajectory.sampleHand(phase.start);
            for (int i = 1; i <= n; ++i)
            {
                const double ta = phase.start + T * (i - 1) / n, tb = phase.start + T * i / n;
                const ArmVector qb = trajectory.sample(tb);
                const Eigen::VectorXd hb = trajectory.sampleHand(tb);
                ++out.segments;
                SegmentCertificate c;
                const CertifiedMotionValidator *v = &free;
                if (carry == Carry::Close)
                    v = &closing;
                else if (carry == Carry::Held)
                {
                    armForwardKinematics(model, rd, qb);
                    const bool early = framePose(rd, model.graspFrame()).translation().z() - zGrasp <
                                       held.supportDepth + options.supportRelease + 1e-3;
                    if (early)
                    {
                        // the object may still touch its support: robot and object checked separately
                        c = robotHeld.certifyMovingHand(qa, qb, ha, hb);
                        v = &carriedOff;
                    }
                    else
                        v = &carried;
                }
                if (c.certified())
                    c = v->certifyMovingHand(qa, qb, ha, hb);
                if (!c.certified())
                {
                    std::ostringstream os;
                    os << phase.name << " at t = " << ta << " s: " << c.describe(*v->scene());
                    out.reason = os.str();
                    out.phase = phase.name;
                    out.failureTime = ta;
                    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                    return out;
                }
                qa = qb;
                ha = hb;
            }
        }
        out.certified = true;
        out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return out;
    }
}  // namespace ompl_grasp
