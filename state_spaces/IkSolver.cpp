#include "ompl_grasp/state_spaces/IkSolver.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace ompl_grasp
{
    namespace
    {
        /** World line (point, unit direction) of arm joint \a a after forward kinematics. */
        void jointLine(const RobotModel &model, const RobotData &data, int a, Eigen::Vector3d &point,
                       Eigen::Vector3d &dir)
        {
            const RobotJoint &j = model.joints()[static_cast<std::size_t>(model.armJoints()[static_cast<std::size_t>(a)])];
            const Eigen::Isometry3d X_WJ = data.X_WL[static_cast<std::size_t>(j.parentLink)] * j.X_PJ;
            point = X_WJ.translation();
            dir = (X_WJ.linear() * j.axis).normalized();
        }

        /** Least-squares meeting point of three joint axes; false if they do not meet within 1e-9 m. */
        bool axesMeet(const RobotModel &model, const RobotData &data, int first, Eigen::Vector3d &x)
        {
            Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
            Eigen::Vector3d b = Eigen::Vector3d::Zero();
            Eigen::Vector3d p[3], u[3];
            for (int k = 0; k < 3; ++k)
            {
                jointLine(model, data, first + k, p[k], u[k]);
                const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - u[k] * u[k].transpose();
                A += P;
                b += P * p[k];
            }
            const Eigen::FullPivLU<Eigen::Matrix3d> lu(A);
            if (lu.rank() < 3)
                return false;
            x = lu.solve(b);
            for (int k = 0; k < 3; ++k)
                if (((x - p[k]) - u[k] * u[k].dot(x - p[k])).norm() > 1e-9)
                    return false;
            return true;
        }

        double slack(const ArmReach &r, double positionTolerance, double orientationTolerance)
        {
            return std::max(0.0, positionTolerance) + std::max(0.0, orientationTolerance) * r.p_FC.norm();
        }
    }  // namespace

    double ArmReach::violation(const Eigen::Isometry3d &X_WF) const
    {
        if (!valid)
            return 0.0;
        const double d = (X_WF * p_FC - p_WS).norm();
        return d > maxDistance ? d - maxDistance : d < minDistance ? minDistance - d : 0.0;
    }

    bool ArmReach::mayReach(const Eigen::Isometry3d &X_WF, double positionTolerance, double orientationTolerance) const
    {
        return !(violation(X_WF) > slack(*this, positionTolerance, orientationTolerance));
    }

    double ArmReach::violationAlong(const Eigen::Isometry3d &X_WF, double travel) const
    {
        if (!valid)
            return 0.0;
        // the wrist centre moves on the segment c0 + s z, s in [0, travel]: its distance to S ranges from the
        // segment's closest point to its farther end
        const double len = std::max(0.0, travel);
        const Eigen::Vector3d c0 = X_WF * p_FC - p_WS;
        const Eigen::Vector3d z = X_WF.linear().col(2);
        const double t = std::min(len, std::max(0.0, -c0.dot(z)));
        const double nearest = (c0 + t * z).norm();
        const double farthest = std::max(c0.norm(), (c0 + len * z).norm());
        return nearest > maxDistance ? nearest - maxDistance : farthest < minDistance ? minDistance - farthest : 0.0;
    }

    bool ArmReach::mayReachAlong(const Eigen::Isometry3d &X_WF, double travel, double positionTolerance,
                                 double orientationTolerance) const
    {
        return !(violationAlong(X_WF, travel) > slack(*this, positionTolerance, orientationTolerance));
    }

    ArmReach computeArmReach(const RobotModel &model, FrameIndex frame)
    {
        ArmReach r;
        r.frame = frame >= 0 ? frame : model.graspFrame();
        if (kArmDof != 7 || model.armJoints().size() != 7 || r.frame < 0)
            return r;
        RobotData data(model);
        const ArmVector lo = model.armLower(), hi = model.armUpper();
        // the structure must hold everywhere: check at the middle and at a few fixed configurations
        for (int c = 0; c < 4; ++c)
        {
            ArmVector q;
            for (int i = 0; i < kArmDof; ++i)
            {
                const double f = c == 0 ? 0.5 : std::fmod(0.137 * (c + 1) * (i + 3) + 0.29 * c, 1.0);
                q[i] = lo[i] + f * (hi[i] - lo[i]);
            }
            armForwardKinematics(model, data, q);
            Eigen::Vector3d s, w;
            if (!axesMeet(model, data, 0, s) || !axesMeet(model, data, 4, w))
                return r;
            const Eigen::Vector3d p_FC = data.X_WL[static_cast<std::size_t>(r.frame)].inverse() * w;
            if (c == 0)
            {
                r.p_WS = s;
                r.p_FC = p_FC;
            }
            else if ((s - r.p_WS).norm() > 1e-9 || (p_FC - r.p_FC).norm() > 1e-9)
                return r;
        }
        // distance over the elbow range (the other joints do not change it)
        const int n = 2000;
        ArmVector q = 0.5 * (lo + hi);
        double dmin = std::numeric_limits<double>::infinity(), dmax = 0.0, prev = -1.0, margin = 0.0;
        for (int k = 0; k <= n; ++k)
        {
            q[3] = lo[3] + (hi[3] - lo[3]) * static_cast<double>(k) / n;
            armForwardKinematics(model, data, q);
            const double d = (data.X_WL[static_cast<std::size_t>(r.frame)] * r.p_FC - r.p_WS).norm();
            dmin = std::min(dmin, d);
            dmax = std::max(dmax, d);
            if (prev >= 0.0)
                margin = std::max(margin, std::abs(d - prev));
            prev = d;
        }
        r.minDistance = std::max(0.0, dmin - margin - 1e-9);
        r.maxDistance = dmax + margin + 1e-9;
        r.valid = true;
        return r;
    }

    bool solveIk(const RobotModel &model, RobotData &data, const IkRequest &request, ompl::RNG &rng, IkResult &result)
    {
        const FrameIndex frame = request.frame >= 0 ? request.frame : model.graspFrame();
        result = IkResult();
        double bestScore = std::numeric_limits<double>::infinity();
        if (!request.X_WF.matrix().allFinite())
            return false;
        if (request.reach && request.reach->valid && request.reach->frame == frame &&
            !request.reach->mayReach(request.X_WF, request.positionTolerance, request.orientationTolerance))
        {
            result.q = request.seed ? request.seed->cwiseMax(model.armLower()).cwiseMin(model.armUpper())
                                    : model.armLower();
            result.positionError = request.reach->violation(request.X_WF);
            result.orientationError = 0.0;
            return false;
        }
        Jacobian6 J;
        Eigen::Matrix<double, 6, 6> A;
        Eigen::Matrix<double, 6, 1> e;
        ArmVector q, dq;
        const double lambda2 = request.damping * request.damping;
        for (int attempt = 0; attempt < request.maxAttempts; ++attempt)
        {
            ++result.attempts;
            if (attempt == 0 && request.seed)
                q = request.seed->cwiseMax(model.armLower()).cwiseMin(model.armUpper());
            else
                for (int i = 0; i < kArmDof; ++i)
                    q[i] = rng.uniformReal(model.armLower()[i], model.armUpper()[i]);
            double prevErr = std::numeric_limits<double>::infinity();
            int stall = 0;
            for (int it = 0; it <= request.maxIterations; ++it)
            {
                armForwardKinematics(model, data, q);
                e = poseError(data.X_WL[frame], request.X_WF);
                const double ep = e.head<3>().norm(), ew = e.tail<3>().norm();
                const double score = ep + 0.1 * ew;
                if (score < bestScore)
                {
                    bestScore = score;
                    result.q = q;
                    result.positionError = ep;
                    result.orientationError = ew;
                }
                if (ep <= request.positionTolerance && ew <= request.orientationTolerance)
                {
                    result.success = true;
                    result.q = q;
                    result.positionError = ep;
                    result.orientationError = ew;
                    return true;
                }
                if (it == request.maxIterations)
                    break;
                if (request.abandonAfter > 0 && it == request.abandonAfter && ep > request.abandonError)
                    break;  // not converging: the next restart is the better bet
                ++result.iterations;
                // stop early when the error no longer decreases (a local minimum or a limit)
                if (score > 0.999 * prevErr)
                {
                    if (++stall >= 6)
                        break;
                }
                else
                    stall = 0;
                prevErr = std::min(prevErr, score);
                computeFrameJacobian(model, data, frame, J);
                A.noalias() = J * J.transpose();
                A.diagonal().array() += lambda2;
                dq.noalias() = J.transpose() * A.ldlt().solve(e);
                const double m = dq.cwiseAbs().maxCoeff();
                if (m > request.maxStep)
                    dq *= request.maxStep / m;
                q = (q + dq).cwiseMax(model.armLower()).cwiseMin(model.armUpper());
            }
        }
        return false;
    }
}  // namespace ompl_grasp
