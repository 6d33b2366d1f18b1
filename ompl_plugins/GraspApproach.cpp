#include "ompl_grasp/ompl_plugins/detail/GraspApproach.h"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "ompl_grasp/state_spaces/ArmStateSpace.h"

namespace ompl_grasp
{
    namespace detail
    {
        Eigen::Isometry3d approachTarget(const GraspGoalRegion &region, const Eigen::Isometry3d &X_WG, double &spread)
        {
            const Eigen::Isometry3d &X_WO = region.targetPose();
            const Primitive &prim = *region.primitive();
            Eigen::Vector3d n_O;
            const Eigen::Vector3d s_O = prim.closestSurfacePoint(X_WO.inverse() * X_WG.translation(), &n_O);
            const Eigen::Vector3d z = -(X_WO.linear() * n_O).normalized();
            const Eigen::Vector3d xCur = X_WG.linear().col(0), yCur = X_WG.linear().col(1);
            Eigen::Vector3d x = xCur - xCur.dot(z) * z;
            if (x.norm() < 1e-6)
                x = z.unitOrthogonal();
            x.normalize();
            spread = 0.0;
            const ShapeType t = prim.type();
            const Eigen::Vector3d axis = X_WO.linear().col(2);
            const bool revolution = t == ShapeType::Cylinder || t == ShapeType::Cone || t == ShapeType::TruncatedCone ||
                                    t == ShapeType::Capsule;
            if (t == ShapeType::Sphere)
                spread = M_PI / 3.0;
            else if (revolution)
            {
                if (std::abs(axis.dot(z)) > std::cos(M_PI / 6.0))
                    spread = M_PI / 3.0;  // onto a cap / an end / the apex
                else
                {
                    Eigen::Vector3d y = axis - axis.dot(z) * z;
                    y.normalize();
                    if (y.dot(yCur) < 0.0)
                        y = -y;
                    x = y.cross(z);
                }
            }
            else if (t == ShapeType::Box)
            {
                // close across the shorter side of the face being approached
                const auto &d = prim.spec().dimensions;
                int faceAxis = 0;
                n_O.cwiseAbs().maxCoeff(&faceAxis);
                int a = (faceAxis + 1) % 3, b = (faceAxis + 2) % 3;
                const int shorter = d[a] <= d[b] ? a : b;
                Eigen::Vector3d xs = X_WO.linear().col(shorter);
                xs = xs - xs.dot(z) * z;
                if (xs.norm() > 1e-6)
                {
                    xs.normalize();
                    x = xs.dot(xCur) < 0.0 ? -xs : xs;
                }
            }
            Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
            X.linear().col(0) = x;
            X.linear().col(1) = z.cross(x);
            X.linear().col(2) = z;
            X.translation() = X_WO * s_O;
            return X;
        }

        void runApproach(const ompl::base::SpaceInformationPtr &si, const RobotModel &model, RobotData &data,
                         const ArmVector &qStart, const Eigen::Isometry3d &X_target, const ApproachSettings &settings,
                         const ompl::base::PlannerTerminationCondition &ptc, ompl::base::State *scratchA,
                         ompl::base::State *scratchB, ApproachOutcome &out)
        {
            out = ApproachOutcome();
            ArmVector q = qStart, dq, qNew;
            Jacobian6 J;
            Eigen::Matrix<double, 6, 6> A;
            Eigen::Matrix<double, 6, 1> e;
            double prev = std::numeric_limits<double>::infinity();
            const double lambda2 = settings.damping * settings.damping;
            for (int step = 0; step < settings.maxSteps; ++step)
            {
                if (ptc)
                {
                    out.interrupted = true;
                    return;
                }
                armForwardKinematics(model, data, q);
                const Eigen::Isometry3d &X = data.X_WL[model.graspFrame()];
                const double dist = poseDistance(X, X_target);
                if (dist < settings.arriveDistance)
                {
                    out.arrived = true;
                    return;
                }
                if (dist >= prev - 1e-6)
                {
                    out.trapped = true;
                    return;
                }
                prev = dist;
                e = poseError(X, X_target);
                const double et = e.head<3>().norm(), er = e.tail<3>().norm();
                if (et > settings.stepTranslation)
                    e.head<3>() *= settings.stepTranslation / et;
                if (er > settings.stepRotation)
                    e.tail<3>() *= settings.stepRotation / er;
                computeFrameJacobian(model, data, model.graspFrame(), J);
                A.noalias() = J * J.transpose();
                A.diagonal().array() += lambda2;
                dq.noalias() = J.transpose() * A.ldlt().solve(e);
                ArmStateSpace::copyFromArm(q, scratchA);
                bool moved = false;
                for (int r = 0; r <= settings.refinements; ++r)
                {
                    qNew = (q + dq).cwiseMax(model.armLower()).cwiseMin(model.armUpper());
                    ArmStateSpace::copyFromArm(qNew, scratchB);
                    if (si->checkMotion(scratchA, scratchB))
                    {
                        out.states.push_back(qNew);
                        moved = true;
                        break;
                    }
                    out.collided = true;
                    dq *= 0.5;
                }
                if (out.collided)
                    return;  // touching (or blocked): the last valid step is just before contact
                if (!moved)
                    return;
                q = qNew;
            }
            out.trapped = true;
        }
    }  // namespace detail
}  // namespace ompl_grasp
