#include "ompl_grasp/state_spaces/IkSolver.h"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

namespace ompl_grasp
{
    bool solveIk(const RobotModel &model, RobotData &data, const IkRequest &request, ompl::RNG &rng, IkResult &result)
    {
        const FrameIndex frame = request.frame >= 0 ? request.frame : model.graspFrame();
        result = IkResult();
        double bestScore = std::numeric_limits<double>::infinity();
        if (!request.X_WF.matrix().allFinite())
            return false;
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
