/* Test helper (also used by bench/transfer_timing.cpp): an independent, brute-force dynamic-programming
   reference for the minimum time of a path under joint velocity and acceleration limits. */
#ifndef OMPL_GRASP_TESTS_DP_REFERENCE_H
#define OMPL_GRASP_TESTS_DP_REFERENCE_H

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "ompl_grasp/ompl_plugins/TimeOptimal.h"
#include "ompl_grasp/ompl_plugins/TimeParameterization.h"

namespace ompl_grasp_test
{
    using ompl_grasp::ArmVector;
    using ompl_grasp::kArmDof;
    using ompl_grasp::PathGeometry;
    using ompl_grasp::TrajectoryLimits;

    /* Independent reference: a brute-force dynamic programme over a fine grid of (s, x = sdot^2), minimum time
       from rest to rest. It is a relaxation (each level stands for the cell just below it, the speed of the
       cell's top is used, each joint's acceleration constraint is checked on its own at the interval's
       midpoint), so on straight paths its optimum is a lower bound of the true one and on curved paths it
       approximates it from below up to the midpoint rule's second-order error; hence a feasible
       parameterisation can only be slower. M path intervals (at least 8 per piece, in proportion to the
       piece's parameter length), K speed levels up to the path's largest velocity bound. */
    inline double dynamicProgrammingOptimum(const PathGeometry &path, const TrajectoryLimits &limits, int M, int K)
    {
        // s grid, piece boundaries included; rest where the path requires it
        std::vector<double> s;
        std::vector<char> rest;
        for (std::size_t p = 0; p < path.size(); ++p)
        {
            const int n = std::max(8, static_cast<int>(std::lround(M * path.piece(p).length / path.length())));
            for (int k = 0; k < n; ++k)
            {
                s.push_back(path.pieceStart(p) + path.piece(p).length * k / n);
                rest.push_back(k == 0 && (p == 0 || path.restBefore(p)) ? 1 : 0);
            }
        }
        s.push_back(path.length());
        rest.push_back(1);
        const std::size_t N = s.size() - 1;

        // pointwise velocity bound at the grid points (not the interval-conservative one of TOPP-RA)
        std::vector<double> X(N + 1);
        double Xtop = 0.0;
        for (std::size_t i = 0; i <= N; ++i)
        {
            ArmVector dq;
            path.evaluate(i < N ? s[i] : std::nextafter(s[i], 0.0), nullptr, &dq, nullptr);
            X[i] = std::numeric_limits<double>::infinity();
            for (int j = 0; j < kArmDof; ++j)
                if (dq[j] != 0.0)
                    X[i] = std::min(X[i], std::pow(limits.maxVelocity[j] / dq[j], 2));
            Xtop = std::max(Xtop, X[i]);
        }
        const double dx = Xtop / K;
        std::vector<double> root(static_cast<std::size_t>(K) + 2);
        for (std::size_t k = 0; k < root.size(); ++k)
            root[k] = std::sqrt(dx * static_cast<double>(k));

        const double inf = std::numeric_limits<double>::infinity();
        std::vector<double> T(root.size(), inf), next(root.size(), inf);
        T[0] = 0.0;
        for (std::size_t i = 0; i < N; ++i)
        {
            const double delta = s[i + 1] - s[i];
            ArmVector dq, ddq;
            path.evaluate(0.5 * (s[i] + s[i + 1]), nullptr, &dq, &ddq);
            auto top = [&](std::size_t g) {
                return rest[g] ? 0 : X[g] / dx >= K ? K + 1 : static_cast<int>(std::floor(X[g] / dx)) + 1;
            };
            const int topHere = top(i), topNext = top(i + 1);
            std::fill(next.begin(), next.end(), inf);
            for (int k = 0; k <= topHere; ++k)
            {
                if (T[k] == inf)
                    continue;
                const double xl = std::max(0.0, dx * (k - 1)), xh = dx * k;
                // per joint: the x' (at s_i+1) that some x in [xl, xh] reaches within the limit at the midpoint
                double lo = 0.0, hi = inf;
                for (int j = 0; j < kArmDof && lo <= hi; ++j)
                {
                    const double a = limits.maxAcceleration[j];
                    const double alpha = dq[j] / (2.0 * delta) + 0.5 * ddq[j];
                    const double beta = -dq[j] / (2.0 * delta) + 0.5 * ddq[j];
                    const double bmin = std::min(beta * xl, beta * xh), bmax = std::max(beta * xl, beta * xh);
                    if (alpha > 0.0)
                    {
                        lo = std::max(lo, (-a - bmax) / alpha);
                        hi = std::min(hi, (a - bmin) / alpha);
                    }
                    else if (alpha < 0.0)
                    {
                        lo = std::max(lo, (a - bmin) / alpha);
                        hi = std::min(hi, (-a - bmax) / alpha);
                    }
                    else if (bmin > a || bmax < -a)
                        hi = -inf;
                }
                if (lo > hi)
                    continue;
                // level m stands for (x_m - dx, x_m]: it meets [lo, hi] when x_m >= lo and x_m - dx <= hi
                const int mLo = std::max(0, static_cast<int>(std::ceil(lo / dx - 1e-12)));
                const int mHi = std::min(topNext, hi == inf ? topNext : static_cast<int>(std::floor(hi / dx)) + 1);
                for (int m = mLo; m <= mHi; ++m)
                {
                    const double speed = root[k] + root[m];
                    if (speed > 0.0)
                        next[m] = std::min(next[m], T[k] + 2.0 * delta / speed);
                }
            }
            std::swap(T, next);
        }
        return T[0];
    }

}  // namespace ompl_grasp_test

#endif
