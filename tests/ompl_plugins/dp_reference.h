/* Test helper (also used by bench/transfer_timing.cpp): an independent, brute-force dynamic-programming
   reference for the minimum time of a path under joint velocity and acceleration limits. */
#ifndef OMPL_GRASP_TESTS_DP_REFERENCE_H
#define OMPL_GRASP_TESTS_DP_REFERENCE_H

#include <algorithm>
#include <cmath>
#include <cstddef>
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

    /* Minimum time (s) over the pieces [first, last) of \a path from rest to rest: a brute-force dynamic programme
       over a grid of (s, sdot). M path intervals (at least 8 per piece, in proportion to the pieces' parameter
       lengths), K + 1 speed levels sdot_k = k dv up to the largest velocity bound of these pieces. It is a
       relaxation: level k stands for the cell (sdot_k-1, sdot_k], a transition between two cells is allowed when
       some pair of their points meets every joint's acceleration limit (each joint on its own, at the interval's
       midpoint, with the interval's constant sddot) and the time uses the cells' top speeds; so on straight
       pieces its optimum is a lower bound of the true one, and on curved pieces it approximates it from below up
       to the midpoint rule's second-order error. */
    inline double dynamicProgrammingSection(const PathGeometry &path, std::size_t first, std::size_t last,
                                            const TrajectoryLimits &limits, int M, int K)
    {
        const double length = path.pieceStart(last - 1) + path.piece(last - 1).length - path.pieceStart(first);
        std::vector<double> s;
        for (std::size_t p = first; p < last; ++p)
        {
            const int n = std::max(8, static_cast<int>(std::lround(M * path.piece(p).length / length)));
            for (int k = 0; k < n; ++k)
                s.push_back(path.pieceStart(p) + path.piece(p).length * k / n);
        }
        s.push_back(path.pieceStart(last - 1) + path.piece(last - 1).length);
        const std::size_t N = s.size() - 1;

        // pointwise velocity bound x <= X at the grid points (evaluated just inside the section at its ends)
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
        const double dv = std::sqrt(Xtop) / K;

        const double inf = std::numeric_limits<double>::infinity();
        std::vector<double> T(static_cast<std::size_t>(K) + 2, inf), next(T.size(), inf);
        T[0] = 0.0;
        auto top = [&](std::size_t g) {
            if (g == 0 || g == N)
                return 0;  // rest at both ends of the section
            const double v = std::sqrt(X[g]) / dv;
            return v >= K ? K + 1 : static_cast<int>(std::floor(v)) + 1;
        };
        for (std::size_t i = 0; i < N; ++i)
        {
            const double delta = s[i + 1] - s[i];
            ArmVector dq, ddq;
            path.evaluate(0.5 * (s[i] + s[i + 1]), nullptr, &dq, &ddq);
            const int topHere = top(i), topNext = top(i + 1);
            std::fill(next.begin(), next.end(), inf);
            for (int k = 0; k <= topHere; ++k)
            {
                if (T[k] == inf)
                    continue;
                const double vl = dv * std::max(k - 1, 0), vh = dv * k;
                const double xl = vl * vl, xh = vh * vh;
                // per joint: the x' (at s_i+1) that some x in [xl, xh] reaches within the limit at the midpoint,
                // where the joint's acceleration is dq (x' - x) / (2 delta) + ddq (x + x') / 2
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
                // cell m, sdot in (dv (m - 1), dv m], meets [sqrt(lo), sqrt(hi)]
                const int mLo = std::max(0, static_cast<int>(std::ceil(std::sqrt(lo) / dv - 1e-12)));
                const int mHi =
                    std::min(topNext, hi == inf ? topNext : static_cast<int>(std::floor(std::sqrt(hi) / dv)) + 1);
                for (int m = mLo; m <= mHi; ++m)
                    if (k + m > 0)
                        next[m] = std::min(next[m], T[k] + 2.0 * delta / (dv * (k + m)));
            }
            std::swap(T, next);
        }
        return T[0];
    }

    /* Independent reference for the minimum time (s) of \a path from rest to rest under \a limits: the path
       splits at its rests (PathGeometry::restBefore) into sections that are independent (at rest at both ends),
       each solved by dynamicProgrammingSection() with M intervals and K speed levels of its own. A relaxation,
       so a feasible parameterisation can only be slower (up to the midpoint rule on curved pieces). */
    inline double dynamicProgrammingOptimum(const PathGeometry &path, const TrajectoryLimits &limits, int M, int K)
    {
        double total = 0.0;
        std::size_t first = 0;
        for (std::size_t p = 1; p <= path.size(); ++p)
            if (p == path.size() || path.restBefore(p))
            {
                total += dynamicProgrammingSection(path, first, p, limits, M, K);
                first = p;
            }
        return total;
    }
}  // namespace ompl_grasp_test

#endif
