#include "ompl_grasp/ompl_plugins/TimeOptimal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "ompl_grasp/Error.h"

namespace ompl_grasp
{
    namespace
    {
        /* Position continuity between pieces (rad). */
        constexpr double kPositionTolerance = 1e-9;
        /* Relative tangent jump (max norm) below which two pieces are passed at speed. */
        constexpr double kTangentTolerance = 1e-6;
        /* Consecutive waypoints closer than this (rad) are one. */
        constexpr double kDuplicateTolerance = 1e-12;
        /* Cap of x = sdot^2 where nothing bounds it (a point where the path does not move to first order). */
        constexpr double kMaxX = 1e12;
        /* Most sub-intervals per grid interval on a curved piece (curveTolerance refinement). */
        constexpr int kMaxSubIntervals = 1000;

        double maxAbs(const ArmVector &v)
        {
            return v.cwiseAbs().maxCoeff();
        }

        void requireFiniteVector(const ArmVector &v, const char *prefix, std::size_t i, const char *field)
        {
            for (int j = 0; j < kArmDof; ++j)
                if (!std::isfinite(v[j]))
                    throwError(prefix, "[", i, "]", field, "[", j, "]: expected a finite value, got ", v[j]);
        }

        ArmVector pieceEnd(const PathGeometry::Piece &p)
        {
            return p.start + p.tangent * p.length + p.curvature * (0.5 * p.length * p.length);
        }

        /* One grid interval: its piece, the local parameter at its start, its length, the tangent at both ends
           and the (constant) curvature. */
        struct Interval
        {
            std::size_t piece = 0;
            double sigma = 0.0;
            double delta = 0.0;
            ArmVector dqA = ArmVector::Zero(), dqB = ArmVector::Zero(), ddq = ArmVector::Zero();
            bool curved = false;
        };

        /* A linear constraint alpha u + beta x <= gamma on (u, x) = (sddot, sdot^2) of one interval. */
        struct Constraint
        {
            double alpha, beta, gamma;
        };

        /* The constraints of interval \a iv with x_i+1 = x + 2 delta u in [0, next]: joint accelerations at both
           ends within +-a_j. At most 4 kArmDof + 2 entries are written to \a out; returns their number. */
        int intervalConstraints(const Interval &iv, const ArmVector &amax, double next, Constraint *out)
        {
            int n = 0;
            for (int j = 0; j < kArmDof; ++j)
            {
                // at s_i: dqA u + ddq x; at s_i+1: dqB u + ddq (x + 2 delta u)
                const double alphaA = iv.dqA[j], alphaB = iv.dqB[j] + 2.0 * iv.delta * iv.ddq[j];
                const double beta = iv.ddq[j];
                if (alphaA != 0.0 || beta != 0.0)
                {
                    out[n++] = {alphaA, beta, amax[j]};
                    out[n++] = {-alphaA, -beta, amax[j]};
                }
                if (alphaB != 0.0 || beta != 0.0)
                {
                    out[n++] = {alphaB, beta, amax[j]};
                    out[n++] = {-alphaB, -beta, amax[j]};
                }
            }
            out[n++] = {2.0 * iv.delta, 1.0, next};  // x_i+1 <= next
            out[n++] = {-2.0 * iv.delta, -1.0, 0.0};  // x_i+1 >= 0
            return n;
        }

        /* Largest x in [0, cap] for which some u satisfies all constraints (Fourier-Motzkin elimination of u:
           every pair of a lower and an upper bound on u gives one bound on x). 0 is always feasible (u = 0,
           x = 0 satisfies every constraint), so the set is [0, result]. */
        double largestControllable(const Constraint *c, int n, double cap)
        {
            double hi = cap;
            int lower[4 * kArmDof + 2], upper[4 * kArmDof + 2];
            int nl = 0, nu = 0;
            for (int k = 0; k < n; ++k)
            {
                if (c[k].alpha < 0.0)
                    lower[nl++] = k;
                else if (c[k].alpha > 0.0)
                    upper[nu++] = k;
                else if (c[k].beta > 0.0)
                    hi = std::min(hi, c[k].gamma / c[k].beta);
            }
            for (int a = 0; a < nl; ++a)
            {
                const Constraint &l = c[lower[a]];
                for (int b = 0; b < nu; ++b)
                {
                    const Constraint &u = c[upper[b]];
                    // alpha_u * (l) + (-alpha_l) * (u): the u terms cancel
                    const double coef = u.alpha * l.beta - l.alpha * u.beta;
                    if (coef > 0.0)
                        hi = std::min(hi, (u.alpha * l.gamma - l.alpha * u.gamma) / coef);
                }
            }
            return std::max(hi, 0.0);
        }

        /* The u range [lo, hi] allowed by the constraints at a given x. */
        void uRange(const Constraint *c, int n, double x, double &lo, double &hi)
        {
            lo = -std::numeric_limits<double>::infinity();
            hi = std::numeric_limits<double>::infinity();
            for (int k = 0; k < n; ++k)
            {
                const double rest = c[k].gamma - c[k].beta * x;
                if (c[k].alpha > 0.0)
                    hi = std::min(hi, rest / c[k].alpha);
                else if (c[k].alpha < 0.0)
                    lo = std::max(lo, rest / c[k].alpha);
            }
        }

        /* Lower bound of the time (s) to traverse a piece, used only to share out the grid: the integral of
           max(max_j |q'_j| / v_j, sqrt(max_j |q''_j| / a_j)) ds (velocity- and curvature-limited speed), by the
           midpoint rule. */
        double pieceWeight(const PathGeometry::Piece &p, const TrajectoryLimits &limits)
        {
            constexpr int kSamples = 8;
            const double curvatureTerm =
                std::sqrt(p.curvature.cwiseAbs().cwiseQuotient(limits.maxAcceleration).maxCoeff());
            double w = 0.0;
            for (int k = 0; k < kSamples; ++k)
            {
                const double s = p.length * (k + 0.5) / kSamples;
                const ArmVector dq = p.tangent + p.curvature * s;
                w += std::max(dq.cwiseAbs().cwiseQuotient(limits.maxVelocity).maxCoeff(), curvatureTerm);
            }
            return w * p.length / kSamples;
        }

        TrajectoryPiece constantAccelerationPiece(double t0, double span, const ArmVector &q0, const ArmVector &q1,
                                                  const ArmVector &v0, const ArmVector &acc, bool blend)
        {
            TrajectoryPiece p;
            p.t0 = t0;
            p.t1 = t0 + span;
            p.q0 = q0;
            p.q1 = q1;
            p.v0 = v0;
            p.acc = acc;
            p.blend = blend;
            return p;
        }

        /* Position and velocity of q(sigma(tau)) on a piece, sigma(tau) = sigma0 + sd0 tau + u tau^2 / 2. */
        void exactState(const PathGeometry::Piece &p, double sigma0, double sd0, double u, double tau, ArmVector &q,
                        ArmVector &qd)
        {
            const double sigma = sigma0 + sd0 * tau + 0.5 * u * tau * tau;
            q = p.start + p.tangent * sigma + p.curvature * (0.5 * sigma * sigma);
            qd = (p.tangent + p.curvature * sigma) * (sd0 + u * tau);
        }
    }  // namespace

    PathGeometry::PathGeometry(std::vector<Piece> pieces) : pieces_(std::move(pieces))
    {
        if (pieces_.empty())
            throwError("PathGeometry: pieces: empty path (expected at least 1 piece)");
        starts_.resize(pieces_.size());
        rest_.assign(pieces_.size(), 0);
        double s = 0.0;
        for (std::size_t i = 0; i < pieces_.size(); ++i)
        {
            const Piece &p = pieces_[i];
            requireFiniteVector(p.start, "PathGeometry: pieces", i, ".start");
            requireFiniteVector(p.tangent, "PathGeometry: pieces", i, ".tangent");
            requireFiniteVector(p.curvature, "PathGeometry: pieces", i, ".curvature");
            if (!std::isfinite(p.length) || !(p.length > 0.0))
                throwError("PathGeometry: pieces[", i, "].length: expected a finite value > 0, got ", p.length);
            if (maxAbs(p.tangent) == 0.0 && maxAbs(p.curvature) == 0.0)
                throwError("PathGeometry: pieces[", i, "]: zero tangent and curvature (the piece does not move)");
            starts_[i] = s;
            s += p.length;
            if (i == 0)
                continue;
            const Piece &prev = pieces_[i - 1];
            const double gap = maxAbs(pieceEnd(prev) - p.start);
            if (!(gap <= kPositionTolerance))
                throwError("PathGeometry: pieces[", i, "].start: ", gap, " rad from the end of pieces[", i - 1,
                           "] (tolerance ", kPositionTolerance, " rad)");
            const ArmVector endTangent = prev.tangent + prev.curvature * prev.length;
            const double scale = std::max(maxAbs(endTangent), maxAbs(p.tangent));
            rest_[i] = maxAbs(endTangent - p.tangent) > kTangentTolerance * scale ? 1 : 0;
        }
    }

    PathGeometry PathGeometry::fromWaypoints(const std::vector<ArmVector> &waypoints)
    {
        for (std::size_t i = 0; i < waypoints.size(); ++i)
            requireFiniteVector(waypoints[i], "PathGeometry::fromWaypoints: waypoints", i, "");
        std::vector<Piece> pieces;
        std::size_t last = 0;
        for (std::size_t i = 1; i < waypoints.size(); ++i)
        {
            const ArmVector d = waypoints[i] - waypoints[last];
            const double length = d.norm();
            if (!(length > kDuplicateTolerance))
                continue;
            Piece p;
            p.start = waypoints[last];
            p.tangent = d / length;
            p.length = length;
            pieces.push_back(p);
            last = i;
        }
        if (pieces.empty())
            throwError("PathGeometry::fromWaypoints: waypoints: expected at least 2 distinct waypoints, got ",
                       waypoints.size(), " waypoint(s) without motion");
        return PathGeometry(std::move(pieces));
    }

    PathGeometry PathGeometry::fromTrajectoryPieces(const std::vector<TrajectoryPiece> &pieces)
    {
        std::vector<Piece> out;
        out.reserve(pieces.size());
        for (const TrajectoryPiece &tp : pieces)
        {
            const double span = tp.t1 - tp.t0;
            if (!(span > 0.0) || tp.q0 == tp.q1)
                continue;
            Piece p;
            p.start = tp.q0;
            if (tp.blend)
            {
                p.tangent = tp.v0;
                p.curvature = tp.acc;
                p.length = span;
            }
            else
            {
                // the faster end velocity as the tangent (exactly the cruise velocity of a blended segment, so
                // that it matches the neighbouring blends); the length projects the chord on it
                const ArmVector d = tp.q1 - tp.q0;
                const ArmVector v1 = tp.v0 + tp.acc * span;
                p.tangent = tp.v0.squaredNorm() >= v1.squaredNorm() ? tp.v0 : v1;
                const double speed2 = p.tangent.squaredNorm();
                if (!(speed2 > 0.0) || !(maxAbs(d) > kDuplicateTolerance))
                    continue;  // a hold, or a sliver left between touching blends
                p.length = d.dot(p.tangent) / speed2;
                if (!(p.length > 0.0))
                    continue;
            }
            out.push_back(p);
        }
        if (out.empty())
            throwError("PathGeometry::fromTrajectoryPieces: pieces: no piece moves the arm");
        return PathGeometry(std::move(out));
    }

    void PathGeometry::evaluate(double s, ArmVector *q, ArmVector *dq, ArmVector *ddq) const
    {
        std::size_t i = static_cast<std::size_t>(std::upper_bound(starts_.begin(), starts_.end(), s) - starts_.begin());
        i = i == 0 ? 0 : i - 1;
        const Piece &p = pieces_[i];
        const double sigma = std::min(std::max(s - starts_[i], 0.0), p.length);
        if (q)
            *q = p.start + p.tangent * sigma + p.curvature * (0.5 * sigma * sigma);
        if (dq)
            *dq = p.tangent + p.curvature * sigma;
        if (ddq)
            *ddq = p.curvature;
    }

    void TimeOptimalOptions::validate() const
    {
        if (gridSize < 2)
            throwError("TimeOptimalOptions.gridSize: expected >= 2 grid points, got ", gridSize);
        if (!std::isfinite(curveTolerance) || !(curveTolerance > 0.0))
            throwError("TimeOptimalOptions.curveTolerance: expected a finite value > 0 (rad), got ", curveTolerance);
    }

    TimeOptimalResult computeTimeOptimal(const PathGeometry &path, const TrajectoryLimits &limits,
                                         const TimeOptimalOptions &options)
    {
        limits.validate();
        options.validate();
        if (path.size() == 0)
            throwError("computeTimeOptimal: path: empty path (no pieces)");
        const ArmVector &vmax = limits.maxVelocity;
        const ArmVector &amax = limits.maxAcceleration;

        // grid: intervals shared out by the pieces' time lower bounds, >= 2 per piece
        std::vector<double> weight(path.size());
        double total = 0.0;
        for (std::size_t p = 0; p < path.size(); ++p)
            total += weight[p] = pieceWeight(path.piece(p), limits);
        std::vector<Interval> grid;
        grid.reserve(static_cast<std::size_t>(options.gridSize) + 2 * path.size());
        std::vector<char> restAt;  // per grid point: rest required
        restAt.reserve(grid.capacity() + 1);
        for (std::size_t p = 0; p < path.size(); ++p)
        {
            const PathGeometry::Piece &piece = path.piece(p);
            const double share = total > 0.0 ? weight[p] / total : 1.0 / static_cast<double>(path.size());
            const long n = std::max(2L, std::lround(share * (options.gridSize - 1)));
            const bool curved = maxAbs(piece.curvature) > 0.0;
            for (long k = 0; k < n; ++k)
            {
                Interval iv;
                iv.piece = p;
                iv.sigma = piece.length * static_cast<double>(k) / static_cast<double>(n);
                const double end =
                    k + 1 == n ? piece.length : piece.length * static_cast<double>(k + 1) / static_cast<double>(n);
                iv.delta = end - iv.sigma;
                iv.dqA = piece.tangent + piece.curvature * iv.sigma;
                iv.dqB = piece.tangent + piece.curvature * end;
                iv.ddq = piece.curvature;
                iv.curved = curved;
                grid.push_back(iv);
                restAt.push_back(k == 0 && (p == 0 || path.restBefore(p)) ? 1 : 0);
            }
        }
        restAt.push_back(1);
        const std::size_t N = grid.size();

        // velocity bound per grid point: per interval the larger |q'_j| of its two ends (|q'_j| is linear on it)
        std::vector<double> xmax(N + 1, kMaxX);
        for (std::size_t i = 0; i < N; ++i)
        {
            double bound = kMaxX;
            for (int j = 0; j < kArmDof; ++j)
            {
                const double d = std::max(std::abs(grid[i].dqA[j]), std::abs(grid[i].dqB[j]));
                if (d > 0.0)
                    bound = std::min(bound, (vmax[j] / d) * (vmax[j] / d));
            }
            xmax[i] = std::min(xmax[i], bound);
            xmax[i + 1] = std::min(xmax[i + 1], bound);
        }
        for (std::size_t i = 0; i <= N; ++i)
            if (restAt[i])
                xmax[i] = 0.0;

        // backward pass: controllable sets [0, K_i]
        TimeOptimalResult result;
        std::vector<double> K(N + 1, 0.0);
        Constraint c[4 * kArmDof + 2];
        for (std::size_t i = N; i-- > 0;)
        {
            const int n = intervalConstraints(grid[i], amax, K[i + 1], c);
            K[i] = xmax[i] > 0.0 ? largestControllable(c, n, xmax[i]) : 0.0;
        }

        // forward pass: greatest reachable x_i+1 inside K_i+1
        result.x.assign(N + 1, 0.0);
        result.u.assign(N, 0.0);
        result.s.resize(N + 1);
        for (std::size_t i = 0; i < N; ++i)
        {
            const Interval &iv = grid[i];
            result.s[i] = path.pieceStart(iv.piece) + iv.sigma;
            const int n = intervalConstraints(iv, amax, K[i + 1], c);
            double lo, hi;
            uRange(c, n, result.x[i], lo, hi);
            // the largest u; rounding can leave lo a hair above hi at the set's edge: the acceleration limits win
            double u = lo > hi ? lo : hi;
            double next = result.x[i] + 2.0 * iv.delta * u;
            if (restAt[i + 1] || next < 0.0 || next > K[i + 1])
            {
                next = restAt[i + 1] ? 0.0 : std::min(std::max(next, 0.0), K[i + 1]);
                u = (next - result.x[i]) / (2.0 * iv.delta);
            }
            result.x[i + 1] = next;
            result.u[i] = u;
        }
        result.s[N] = path.length();

        // pieces: exact on straight intervals (merged while u stays the same), Hermite pairs on curved ones
        double t = 0.0;
        result.pieces.reserve(2 * N);
        for (std::size_t i = 0; i < N; ++i)
        {
            const Interval &iv = grid[i];
            const PathGeometry::Piece &piece = path.piece(iv.piece);
            const double sd0 = std::sqrt(result.x[i]), sd1 = std::sqrt(result.x[i + 1]);
            if (!(sd0 + sd1 > 0.0))
                throwError("computeTimeOptimal: the path cannot be traversed at grid interval ", i,
                           " (zero speed at both ends); increase TimeOptimalOptions.gridSize");
            const double h = 2.0 * iv.delta / (sd0 + sd1);
            const double u = result.u[i];
            const ArmVector q0 = piece.start + piece.tangent * iv.sigma + piece.curvature * (0.5 * iv.sigma * iv.sigma);
            const double sigma1 = iv.sigma + iv.delta;
            const ArmVector q1 = piece.start + piece.tangent * sigma1 + piece.curvature * (0.5 * sigma1 * sigma1);
            if (!iv.curved)
            {
                TrajectoryPiece *prev = result.pieces.empty() ? nullptr : &result.pieces.back();
                const double uPrev = i > 0 ? result.u[i - 1] : 0.0;
                if (prev && i > 0 && grid[i - 1].piece == iv.piece &&
                    std::abs(uPrev - u) <= 1e-12 * std::max(std::abs(u), std::abs(uPrev)))
                {
                    prev->t1 = t + h;
                    prev->q1 = q1;
                }
                else
                    result.pieces.push_back(
                        constantAccelerationPiece(t, h, q0, q1, piece.tangent * sd0, piece.tangent * u, false));
                t += h;
                continue;
            }
            // q(t) is a quartic here: f''' = 3 q'' sdot u, f'''' = 3 q'' u^2; the two-piece C1 quadratic
            // through the exact end states deviates by at most h^3 |f'''| / 324 + h^4 |f''''| / 240
            const double fm3 = 3.0 * maxAbs(iv.ddq) * std::max(sd0, sd1) * std::abs(u);
            const double fm4 = 3.0 * maxAbs(iv.ddq) * u * u;
            int m = 1;
            auto bound = [&](int parts) {
                const double hs = h / parts;
                return hs * hs * hs * fm3 / 324.0 + hs * hs * hs * hs * fm4 / 240.0;
            };
            while (m < kMaxSubIntervals && bound(m) > options.curveTolerance)
                m *= 2;
            m = std::min(m, kMaxSubIntervals);
            ArmVector fa = q0, va = piece.tangent * sd0 + piece.curvature * (iv.sigma * sd0), fb, vb;
            for (int k = 0; k < m; ++k)
            {
                const double ta = h * k / m, tb = k + 1 == m ? h : h * (k + 1) / m, hs = tb - ta;
                if (k + 1 == m)
                {
                    fb = q1;
                    vb = (piece.tangent + piece.curvature * sigma1) * sd1;
                }
                else
                    exactState(piece, iv.sigma, sd0, u, tb, fb, vb);
                const ArmVector a1 = (fb - fa - va * hs) * (4.0 / (hs * hs)) - (vb - va) / hs;
                const ArmVector a2 = (vb - va) * (2.0 / hs) - a1;
                const ArmVector mid = fa + va * (0.5 * hs) + a1 * (0.125 * hs * hs);
                const ArmVector vmid = va + a1 * (0.5 * hs);
                result.pieces.push_back(constantAccelerationPiece(t + ta, 0.5 * hs, fa, mid, va, a1, true));
                result.pieces.push_back(
                    constantAccelerationPiece(t + ta + 0.5 * hs, 0.5 * hs, mid, fb, vmid, a2, true));
                fa = fb;
                va = vb;
            }
            result.pieces.back().t1 = t + h;
            t += h;
        }
        result.profileDuration = t;

        // stretch time if a piece exceeds a limit (rounding, or the curve approximation): velocities scale with
        // 1 / k, accelerations with 1 / k^2
        double ratio = 1.0;
        for (const TrajectoryPiece &p : result.pieces)
        {
            const ArmVector v1 = p.v0 + p.acc * (p.t1 - p.t0);
            for (int j = 0; j < kArmDof; ++j)
            {
                ratio = std::max(ratio, std::abs(p.acc[j]) / amax[j]);
                const double v = std::max(std::abs(p.v0[j]), std::abs(v1[j])) / vmax[j];
                ratio = std::max(ratio, v * v);
            }
        }
        result.timeScale = std::sqrt(ratio);
        if (ratio > 1.0)
        {
            const double k = result.timeScale;
            for (TrajectoryPiece &p : result.pieces)
            {
                p.t0 *= k;
                p.t1 *= k;
                p.v0 /= k;
                p.acc /= ratio;
            }
        }
        result.duration = result.pieces.back().t1;
        return result;
    }
}  // namespace ompl_grasp
