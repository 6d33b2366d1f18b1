#include "ompl_grasp/ompl_plugins/TimeParameterization.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/ompl_plugins/TimeOptimal.h"
#include "TrajectoryEvaluation.h"

namespace ompl_grasp
{
    namespace
    {
        /* Geometric floor of the path tolerance: collinearity and duplicate tests never get stricter than
           this, so that points collinear up to rounding are merged even with pathTolerance = 0. */
        constexpr double kRoundingTolerance = 1e-12;
        /* Floor of the state-continuity tolerance between phases. */
        constexpr double kContinuityTolerance = 1e-9;
        /* Largest number of samples build() produces (guards against a tiny dt on a long motion). */
        constexpr double kMaxSamples = 1e8;

        std::string phasePrefix(const std::string &phase)
        {
            return "trajectory phase '" + phase + "': ";
        }

        void requireFinite(const Eigen::VectorXd &v, const std::string &prefix, const char *field)
        {
            for (Eigen::Index i = 0; i < v.size(); ++i)
                if (!std::isfinite(v[i]))
                    throwError(prefix, field, "[", i, "]: expected a finite value, got ", v[i]);
        }

        double maxAbsDifference(const Eigen::VectorXd &a, const Eigen::VectorXd &b)
        {
            double d = 0.0;
            for (Eigen::Index i = 0; i < a.size(); ++i)
                d = std::max(d, std::abs(a[i] - b[i]));
            return d;
        }

        /* Where d[m] lies relative to the chord d[a] -> d[b]: false if it is farther than tol from the chord
           segment; otherwise s receives its arc length along the chord. */
        bool nearChord(const std::vector<ArmVector> &d, std::size_t a, std::size_t b, std::size_t m, double tol,
                       double &s)
        {
            const ArmVector c = d[b] - d[a];
            const double length = c.norm();
            const ArmVector r = d[m] - d[a];
            if (!(length > 0.0))
                return r.norm() <= tol && (s = 0.0, true);
            const ArmVector u = c / length;
            s = r.dot(u);
            return s >= -tol && s <= length + tol && (r - s * u).norm() <= tol;
        }

        /* True when d[a+1 .. b-1] all lie within tol of the chord d[a] -> d[b], in order along it (arc length
           non-decreasing up to tol). Then replacing them by the chord moves the path by at most tol. */
        bool chordCovers(const std::vector<ArmVector> &d, std::size_t a, std::size_t b, double tol)
        {
            double previous = 0.0, s = 0.0;
            for (std::size_t m = a + 1; m < b; ++m)
            {
                if (!nearChord(d, a, b, m, tol, s) || s < previous - tol)
                    return false;
                previous = std::max(previous, s);
            }
            return true;
        }

        /* The end b > a of the straight segment that starts at d[a]: d[a+1 .. b-1] are covered by the chord
           d[a] -> d[b] (chordCovers). Grows the chord while its newest intermediate point lies on it (linear
           time on a collinear run), verifies the whole run once, and if slowly drifting points make that fail,
           binary-searches the longest covering chord (d[a] -> d[a+1] always covers). */
        std::size_t segmentEnd(const std::vector<ArmVector> &d, std::size_t a, double tol)
        {
            std::size_t b = a + 1;
            double previous = 0.0, s = 0.0;
            while (b + 1 < d.size() && nearChord(d, a, b + 1, b, tol, s) && s >= previous - tol)
            {
                previous = std::max(previous, s);
                ++b;
            }
            if (chordCovers(d, a, b, tol))
                return b;
            std::size_t lo = a + 1, hi = b;  // lo covers, hi does not
            while (hi - lo > 1)
            {
                const std::size_t mid = lo + (hi - lo) / 2;
                if (chordCovers(d, a, mid, tol))
                    lo = mid;
                else
                    hi = mid;
            }
            return lo;
        }

        /* The vertices of the straight segments the path is executed as: near-duplicates (within tol of the
           previous kept point) dropped, runs of collinear points (within tol) merged. The first and last
           vertices are exactly the first and last waypoints. */
        std::vector<ArmVector> straightSegments(const std::vector<ArmVector> &path, double tol)
        {
            std::vector<ArmVector> d;
            d.reserve(path.size());
            d.push_back(path.front());
            for (std::size_t i = 1; i < path.size(); ++i)
                if ((path[i] - d.back()).norm() > tol)
                    d.push_back(path[i]);
            if (d.back() != path.back())
            {
                if (d.size() > 1)
                    d.back() = path.back();
                else
                    d.push_back(path.back());
            }

            std::vector<ArmVector> vertices;
            vertices.reserve(d.size());
            vertices.push_back(d.front());
            for (std::size_t a = 0; a + 1 < d.size();)
            {
                a = segmentEnd(d, a, tol);
                vertices.push_back(d[a]);
            }
            return vertices;
        }

        TrajectoryPiece makePiece(double t0, double t1, const ArmVector &q0, const ArmVector &q1, const ArmVector &v0,
                                  const ArmVector &acc, const Eigen::VectorXd &hand0, const Eigen::VectorXd &hand1,
                                  bool blend = false)
        {
            TrajectoryPiece p;
            p.t0 = t0;
            p.t1 = t1;
            p.q0 = q0;
            p.q1 = q1;
            p.v0 = v0;
            p.acc = acc;
            p.blend = blend;
            p.hand0 = hand0;
            p.hand1 = hand1;
            return p;
        }

        /* Path velocity and acceleration limits along the unit joint-space direction u: min_j v_j / |u_j| and
           min_j a_j / |u_j| over the joints that move. */
        void projectLimits(const ArmVector &u, const TrajectoryLimits &limits, double &vs, double &as)
        {
            vs = std::numeric_limits<double>::infinity();
            as = std::numeric_limits<double>::infinity();
            for (int j = 0; j < kArmDof; ++j)
            {
                const double uj = std::abs(u[j]);
                if (uj > 0.0)
                {
                    vs = std::min(vs, limits.maxVelocity[j] / uj);
                    as = std::min(as, limits.maxAcceleration[j] / uj);
                }
            }
        }

        /* Rest-to-rest time-optimal profile along the straight segment P -> Q (bang-coast-bang under the
           projected path limits); appends its pieces from time t and advances t. */
        void appendSegment(const ArmVector &P, const ArmVector &Q, const Eigen::VectorXd &hand,
                           const TrajectoryLimits &limits, double &t, std::vector<TrajectoryPiece> &pieces)
        {
            const ArmVector delta = Q - P;
            const double length = delta.norm();
            if (!(length > 0.0))
                return;
            const ArmVector u = delta / length;
            double vs, as;
            projectLimits(u, limits, vs, as);
            double ta = vs / as;
            const double da = 0.5 * vs * ta;
            if (2.0 * da >= length)
            {
                // Triangle: full acceleration to the midpoint, full braking after it.
                const double peak = std::sqrt(length * as);
                ta = peak / as;
                const ArmVector mid = P + 0.5 * delta;
                pieces.push_back(makePiece(t, t + ta, P, mid, ArmVector::Zero(), u * as, hand, hand));
                pieces.push_back(makePiece(t + ta, t + 2.0 * ta, mid, Q, u * peak, -u * as, hand, hand));
                t += 2.0 * ta;
                return;
            }
            const double tc = (length - 2.0 * da) / vs;
            const ArmVector A = P + delta * (da / length);
            const ArmVector B = Q - delta * (da / length);
            pieces.push_back(makePiece(t, t + ta, P, A, ArmVector::Zero(), u * as, hand, hand));
            pieces.push_back(makePiece(t + ta, t + ta + tc, A, B, u * vs, ArmVector::Zero(), hand, hand));
            pieces.push_back(makePiece(t + ta + tc, t + 2.0 * ta + tc, B, Q, u * vs, -u * as, hand, hand));
            t += 2.0 * ta + tc;
        }

        /* Duration (s) of a blend that changes the joint velocities from a to b at the acceleration limits:
           max_j |b_j - a_j| / amax_j. */
        double blendDuration(const ArmVector &a, const ArmVector &b, const ArmVector &amax)
        {
            double tb = 0.0;
            for (int j = 0; j < kArmDof; ++j)
                tb = std::max(tb, std::abs(b[j] - a[j]) / amax[j]);
            return tb;
        }

        /* Growth factor of a segment's time per blend shrink (CornerBlending::maxShrinks). */
        constexpr double kShrinkFactor = 1.5;
        /* Sweeps of the overlap repair before giving up on blending (then every corner stops). */
        constexpr int kMaxRepairSweeps = 200;

        /* The blended execution of a polyline w[0..n] (Craig's linear segments with parabolic blends): per
           segment i its time T[i] between the waypoint times of w[i] and w[i+1] and its velocity v[i] =
           (w[i+1] - w[i]) / T[i]; per vertex k the blend durations tbIn[k] (arriving) and tbOut[k] (leaving).
           At a blended corner tbIn = tbOut is one blend centred on the waypoint time; at a stop (always the
           first and last vertex) the arm brakes to rest at w[k] in tbIn and starts again in tbOut, which adds
           (tbIn + tbOut) / 2 to the time. Segment i is feasible when tbOut[i] / 2 + tbIn[i + 1] / 2 <= T[i]. */
        class BlendPlan
        {
        public:
            BlendPlan(const std::vector<ArmVector> &w, const TrajectoryLimits &limits)
              : w_(&w), limits_(&limits), n_(w.size() - 1), base_(n_), T_(n_), v_(n_), stop_(n_ + 1, 0),
                level_(n_ + 1, 0), floorBefore_(n_ + 1, 0.0), floorAfter_(n_ + 1, 0.0), tbIn_(n_ + 1, 0.0),
                tbOut_(n_ + 1, 0.0)
            {
                stop_.front() = stop_.back() = 1;
                for (std::size_t i = 0; i < n_; ++i)
                    base_[i] = ((*w_)[i + 1] - (*w_)[i]).cwiseAbs().cwiseQuotient(limits_->maxVelocity).maxCoeff();
            }

            /* Segment times from the velocity limits and the corners' shrinks (time floors of their two
               segments), overlaps repaired; blend times. */
            void schedule()
            {
                for (std::size_t i = 0; i < n_; ++i)
                {
                    T_[i] = std::max(base_[i], std::max(floorAfter_[i], floorBefore_[i + 1]));
                    v_[i] = ((*w_)[i + 1] - (*w_)[i]) / T_[i];
                }
                bool feasible = false;
                for (int sweep = 0; sweep < kMaxRepairSweeps && !feasible; ++sweep)
                {
                    feasible = true;
                    for (std::size_t i = 0; i < n_; ++i)
                        if (need(i, T_[i]) > T_[i])
                        {
                            repair(i);
                            feasible = false;
                        }
                }
                if (!feasible)
                {
                    // never seen; a stop at every corner is always feasible after one repair per segment
                    std::fill(stop_.begin(), stop_.end(), 1);
                    for (std::size_t i = 0; i < n_; ++i)
                        if (need(i, T_[i]) > T_[i])
                            repair(i);
                }
                for (std::size_t k = 0; k <= n_; ++k)
                {
                    const ArmVector before = k > 0 ? v_[k - 1] : ArmVector::Zero();
                    const ArmVector after = k < n_ ? v_[k] : ArmVector::Zero();
                    if (stop_[k])
                    {
                        tbIn_[k] = blendDuration(before, ArmVector::Zero(), limits_->maxAcceleration);
                        tbOut_[k] = blendDuration(ArmVector::Zero(), after, limits_->maxAcceleration);
                    }
                    else
                        tbIn_[k] = tbOut_[k] = blendDuration(before, after, limits_->maxAcceleration);
                }
            }

            /* Total time (s) of the last schedule(). */
            double duration() const
            {
                double t = 0.0;
                for (std::size_t i = 0; i < n_; ++i)
                    t += T_[i];
                for (std::size_t k = 0; k <= n_; ++k)
                    if (stop_[k])
                        t += 0.5 * (tbIn_[k] + tbOut_[k]);
                return t;
            }

            /* The blend of interior corner k of the last schedule(): q(s) = q0 + v_k-1 s + acc s^2 / 2 for s in
               [0, tb]. */
            void blendAt(std::size_t k, ArmVector &q0, ArmVector &v0, ArmVector &acc, double &tb) const
            {
                tb = tbIn_[k];
                v0 = v_[k - 1];
                q0 = (*w_)[k] - v_[k - 1] * (0.5 * tb);
                acc = tb > 0.0 ? ArmVector((v_[k] - v_[k - 1]) / tb) : ArmVector::Zero();
            }

            /* Append the pieces from time t (advanced to the end). */
            void append(const Eigen::VectorXd &hand, double &t, std::vector<TrajectoryPiece> &pieces) const
            {
                const ArmVector zero = ArmVector::Zero();
                auto push = [&](double span, const ArmVector &q0, const ArmVector &q1, const ArmVector &v0,
                                const ArmVector &acc, bool blend) {
                    if (!(span > 0.0))
                        return;
                    pieces.push_back(makePiece(t, t + span, q0, q1, v0, acc, hand, hand, blend));
                    t += span;
                };
                for (std::size_t k = 0; k <= n_; ++k)
                {
                    if (stop_[k])
                    {
                        if (k > 0 && tbIn_[k] > 0.0)
                            push(tbIn_[k], (*w_)[k] - v_[k - 1] * (0.5 * tbIn_[k]), (*w_)[k], v_[k - 1],
                                 -v_[k - 1] / tbIn_[k], false);
                        if (k < n_ && tbOut_[k] > 0.0)
                            push(tbOut_[k], (*w_)[k], (*w_)[k] + v_[k] * (0.5 * tbOut_[k]), zero, v_[k] / tbOut_[k], false);
                    }
                    else if (tbIn_[k] > 0.0)
                        push(tbIn_[k], (*w_)[k] - v_[k - 1] * (0.5 * tbIn_[k]), (*w_)[k] + v_[k] * (0.5 * tbIn_[k]),
                             v_[k - 1], (v_[k] - v_[k - 1]) / tbIn_[k], true);
                    if (k < n_)
                    {
                        const double hs = 0.5 * tbOut_[k], he = 0.5 * tbIn_[k + 1];
                        push(T_[k] - hs - he, (*w_)[k] + v_[k] * hs, (*w_)[k + 1] - v_[k] * he, v_[k], zero, false);
                    }
                }
            }

            std::size_t corners() const
            {
                return n_ - 1;
            }
            bool stopped(std::size_t k) const
            {
                return stop_[k] != 0;
            }
            int level(std::size_t k) const
            {
                return level_[k];
            }
            /* Corner k becomes a stop; its shrinks are undone. */
            void setStop(std::size_t k)
            {
                stop_[k] = 1;
                floorBefore_[k] = floorAfter_[k] = 0.0;
            }
            /* Shrink the blend at corner k: its two segments at least kShrinkFactor times slower than in the
               last schedule(). */
            void shrink(std::size_t k)
            {
                ++level_[k];
                floorBefore_[k] = kShrinkFactor * T_[k - 1];
                floorAfter_[k] = kShrinkFactor * T_[k];
            }
            /* Largest per-joint speed (rad/s) in the blend at corner k. */
            double blendSpeed(std::size_t k) const
            {
                return v_[k - 1].cwiseAbs().cwiseMax(v_[k].cwiseAbs()).maxCoeff();
            }

        private:
            /* Blend time the segment i needs at time T (its neighbours' velocities fixed): half its start and
               half its end blend. */
            double need(std::size_t i, double T) const
            {
                const ArmVector vi = ((*w_)[i + 1] - (*w_)[i]) / T;
                const ArmVector zero = ArmVector::Zero();
                const ArmVector &before = stop_[i] ? zero : v_[i - 1];
                const ArmVector &after = stop_[i + 1] ? zero : v_[i + 1];
                return 0.5 * (blendDuration(before, vi, limits_->maxAcceleration) +
                              blendDuration(vi, after, limits_->maxAcceleration));
            }

            /* Slow segment i to (nearly) the shortest time at which its blends fit: double until they do, then
               bisect; ends on the feasible side. */
            void repair(std::size_t i)
            {
                double lo = T_[i], hi = 2.0 * T_[i];
                for (int k = 0; k < 200 && need(i, hi) > hi; ++k)
                {
                    lo = hi;
                    hi *= 2.0;
                }
                for (int k = 0; k < 60 && hi - lo > 1e-12 * hi; ++k)
                {
                    const double mid = 0.5 * (lo + hi);
                    if (need(i, mid) > mid)
                        lo = mid;
                    else
                        hi = mid;
                }
                T_[i] = hi;
                v_[i] = ((*w_)[i + 1] - (*w_)[i]) / hi;
            }

            const std::vector<ArmVector> *w_;
            const TrajectoryLimits *limits_;
            std::size_t n_;
            std::vector<double> base_, T_;
            std::vector<ArmVector> v_;
            std::vector<char> stop_;
            std::vector<int> level_;
            std::vector<double> floorBefore_, floorAfter_;  // per corner: time floors of its two segments (s)
            std::vector<double> tbIn_, tbOut_;
        };

        /* A blend as checked: start, initial velocity, acceleration, duration. */
        struct CheckedBlend
        {
            ArmVector q0 = ArmVector::Zero(), v0 = ArmVector::Zero(), acc = ArmVector::Zero();
            double tb = -1.0;
            bool valid = false;
        };

        /* The blend at corner k of \a plan passes blending.isValid at states no more than blending.resolution rad
           apart in every joint (both ends included). \a cache holds the last blend checked at this corner: an
           identical blend is not checked again. */
        bool blendValid(const BlendPlan &plan, std::size_t k, const CornerBlending &blending, CheckedBlend &cache)
        {
            ArmVector q0, v0, acc;
            double tb;
            plan.blendAt(k, q0, v0, acc, tb);
            if (!(tb > 0.0))
                return true;
            if (tb == cache.tb && q0 == cache.q0 && v0 == cache.v0 && acc == cache.acc)
                return cache.valid;
            cache.q0 = q0;
            cache.v0 = v0;
            cache.acc = acc;
            cache.tb = tb;
            // the joint speeds change linearly in the blend: no joint moves faster than at its ends
            const double travel = plan.blendSpeed(k) * tb;
            const int steps = std::max(1, static_cast<int>(std::ceil(travel / blending.resolution)));
            ArmVector q;
            cache.valid = true;
            for (int m = 0; m <= steps && cache.valid; ++m)
            {
                const double s = tb * m / steps;
                q = q0 + v0 * s + (0.5 * s * s) * acc;
                cache.valid = blending.isValid(q);
            }
            return cache.valid;
        }

        /* The blended execution of the polyline \a vertices (real corners only): every corner blended, then,
           while a blend is rejected, that corner shrunk (if faster than stopping) or stopped. Appends the pieces
           from t; counts blended and stopped corners. preferShrink: shrink while maxShrinks allows, even where the
           blended timing would stop sooner (for a curve that is retimed afterwards: its slowed segments then run
           at full speed again), and no fallback to stops everywhere. */
        void appendBlended(const std::vector<ArmVector> &vertices, const Eigen::VectorXd &hand,
                           const TrajectoryLimits &limits, const CornerBlending &blending, double &t,
                           std::vector<TrajectoryPiece> &pieces, int &blended, int &stopped, bool preferShrink = false)
        {
            BlendPlan plan(vertices, limits);
            plan.schedule();
            std::vector<CheckedBlend> cache(vertices.size());
            const std::size_t corners = plan.corners();
            // each round escalates one corner by one step: at most (maxShrinks + 1) rounds per corner
            for (std::size_t round = 0; round <= corners * static_cast<std::size_t>(blending.maxShrinks + 1); ++round)
            {
                std::size_t rejected = 0;
                for (std::size_t k = 1; k <= corners && rejected == 0; ++k)
                    if (!plan.stopped(k) && !blendValid(plan, k, blending, cache[k]))
                        rejected = k;
                if (rejected == 0)
                    break;
                BlendPlan stopPlan = plan;
                stopPlan.setStop(rejected);
                stopPlan.schedule();
                bool shrunk = false;
                if (plan.level(rejected) < blending.maxShrinks)
                {
                    BlendPlan shrinkPlan = plan;
                    shrinkPlan.shrink(rejected);
                    shrinkPlan.schedule();
                    if (preferShrink || shrinkPlan.duration() < stopPlan.duration())
                    {
                        plan = std::move(shrinkPlan);
                        shrunk = true;
                    }
                }
                if (!shrunk)
                    plan = std::move(stopPlan);
            }
            // greedy choices can in rare cases end slower than stopping everywhere: never slower than that
            if (!preferShrink)
            {
                BlendPlan allStops(vertices, limits);
                for (std::size_t k = 1; k <= corners; ++k)
                    allStops.setStop(k);
                allStops.schedule();
                if (allStops.duration() < plan.duration())
                    plan = std::move(allStops);
            }
            blended = stopped = 0;
            for (std::size_t k = 1; k <= corners; ++k)
                ++(plan.stopped(k) ? stopped : blended);
            plan.append(hand, t, pieces);
        }

    }  // namespace

    double segmentDuration(const ArmVector &a, const ArmVector &b, const TrajectoryLimits &limits)
    {
        const ArmVector d = b - a;
        const double length = d.norm();
        if (!(length > 0.0))
            return 0.0;
        double vs, as;
        projectLimits(d / length, limits, vs, as);
        if (length >= vs * vs / as)
            return length / vs + vs / as;
        return 2.0 * std::sqrt(length / as);
    }

    double blendedPathDuration(const std::vector<ArmVector> &waypoints, const TrajectoryLimits &limits)
    {
        limits.validate();
        for (std::size_t i = 0; i < waypoints.size(); ++i)
            for (int j = 0; j < kArmDof; ++j)
                if (!std::isfinite(waypoints[i][j]))
                    throwError("blendedPathDuration: waypoints[", i, "][", j, "]: expected a finite joint value (rad), got ",
                               waypoints[i][j]);
        if (waypoints.size() < 2)
            return 0.0;
        const std::vector<ArmVector> vertices =
            straightSegments(waypoints, std::max(limits.pathTolerance, kRoundingTolerance));
        if (vertices.size() < 2)
            return 0.0;
        if (vertices.size() == 2)
            return segmentDuration(vertices[0], vertices[1], limits);
        BlendPlan plan(vertices, limits);
        plan.schedule();
        return plan.duration();
    }

    void CornerBlending::validate() const
    {
        if (!std::isfinite(resolution) || !(resolution > 0.0))
            throwError("CornerBlending.resolution: expected a finite check resolution > 0 (rad), got ", resolution);
        if (maxShrinks < 0 || maxShrinks > 20)
            throwError("CornerBlending.maxShrinks: expected 0 .. 20, got ", maxShrinks);
        if (enabled && !isValid)
            throwError("CornerBlending.isValid: empty validity callback (required when blending is enabled)");
        if (timeOptimal && !enabled)
            throwError("CornerBlending.timeOptimal: requires enabled (a path with a stop at every corner is already "
                       "time-optimal rest to rest)");
        if (gridSize < 2)
            throwError("CornerBlending.gridSize: expected >= 2 grid points, got ", gridSize);
    }

    TrajectoryBuilder::TrajectoryBuilder(TrajectoryLimits limits, double dt) : limits_(std::move(limits)), dt_(dt)
    {
        limits_.validate();
        if (!std::isfinite(dt_) || !(dt_ > 0.0))
            throwError("TrajectoryBuilder: dt: expected a finite sampling period > 0 (s), got ", dt_);
        boundVelocity_ = limits_.maxVelocity;
    }

    void TrajectoryBuilder::setLimits(const TrajectoryLimits &limits)
    {
        limits.validate();
        limits_ = limits;
    }

    void TrajectoryBuilder::addArmPath(const std::vector<ArmVector> &waypoints, const Eigen::VectorXd &hand,
                                       const std::string &phase, const CornerBlending &blending)
    {
        const std::string prefix = phasePrefix(phase);
        try
        {
            blending.validate();
        }
        catch (const Error &e)
        {
            throwError(prefix, e.what());
        }
        if (waypoints.empty())
            throwError(prefix, "waypoints: empty path (expected at least 1 waypoint)");
        for (std::size_t i = 0; i < waypoints.size(); ++i)
            for (int j = 0; j < kArmDof; ++j)
                if (!std::isfinite(waypoints[i][j]))
                    throwError(prefix, "waypoints[", i, "][", j, "]: expected a finite joint value (rad), got ",
                               waypoints[i][j]);
        requireFinite(hand, prefix, "hand");

        const double continuity = std::max(limits_.pathTolerance, kContinuityTolerance);
        std::vector<ArmVector> path(waypoints);
        if (hasState_)
        {
            if (hand.size() != hand_.size())
                throwError(prefix, "hand: expected ", hand_.size(), " values (the size of the current hand), got ",
                           hand.size());
            const double dh = maxAbsDifference(hand, hand_);
            if (dh > continuity)
                throwError(prefix, "hand: differs from the current hand by ", dh, " rad (tolerance ", continuity,
                           "); add a hand motion first");
            const double dq = (waypoints.front() - arm_).norm();
            if (dq > continuity)
                throwError(prefix, "waypoints[0]: differs from the current arm configuration by ", dq,
                           " rad (tolerance ", continuity, "); a path must start where the previous phase ended");
            path.front() = arm_;
        }
        else
            hand_ = hand;

        double lowerBound = 0.0;
        for (std::size_t i = 0; i + 1 < path.size(); ++i)
            lowerBound += (path[i + 1] - path[i]).cwiseAbs().cwiseQuotient(boundVelocity_).maxCoeff();

        const double start = time_;
        const std::size_t before = pieces_.size();
        const std::vector<ArmVector> vertices =
            straightSegments(path, std::max(limits_.pathTolerance, kRoundingTolerance));
        int blended = 0, stopped = 0;
        bool retimed = false;
        if (blending.enabled && vertices.size() >= 3 && blending.timeOptimal)
        {
            // the blended path's curve retimed (TimeOptimal.h), and where corners stopped the curve with them
            // shrunk as far as maxShrinks allows, retimed: the fastest of these and the blended timing is kept
            std::vector<TrajectoryPiece> best;
            double end = 0.0;
            appendBlended(vertices, hand_, limits_, blending, end, best, blended, stopped);
            TimeOptimalOptions topp;
            topp.gridSize = blending.gridSize;
            TimeOptimalResult optimal = computeTimeOptimal(PathGeometry::fromTrajectoryPieces(best), limits_, topp);
            if (optimal.duration < end)
            {
                best = std::move(optimal.pieces);
                end = optimal.duration;
                retimed = true;
            }
            if (stopped > 0 && blending.maxShrinks > 0)
            {
                std::vector<TrajectoryPiece> shrunk;
                double shrunkEnd = 0.0;
                int shrunkBlended = 0, shrunkStopped = 0;
                appendBlended(vertices, hand_, limits_, blending, shrunkEnd, shrunk, shrunkBlended, shrunkStopped, true);
                TimeOptimalResult alternative =
                    computeTimeOptimal(PathGeometry::fromTrajectoryPieces(shrunk), limits_, topp);
                if (alternative.duration < end)
                {
                    best = std::move(alternative.pieces);
                    end = alternative.duration;
                    retimed = true;
                    blended = shrunkBlended;
                    stopped = shrunkStopped;
                }
            }
            best.back().q1 = vertices.back();  // exactly (the retimed curve ends there up to rounding)
            for (TrajectoryPiece &p : best)
            {
                p.t0 += time_;
                p.t1 += time_;
                p.hand0 = p.hand1 = hand_;
                pieces_.push_back(std::move(p));
            }
            time_ += end;
        }
        else if (blending.enabled && vertices.size() >= 3)
            appendBlended(vertices, hand_, limits_, blending, time_, pieces_, blended, stopped);
        else
            for (std::size_t i = 0; i + 1 < vertices.size(); ++i)
                appendSegment(vertices[i], vertices[i + 1], hand_, limits_, time_, pieces_);
        if (pieces_.size() == before)
            pieces_.push_back(makePiece(time_, time_, path.back(), path.back(), ArmVector::Zero(), ArmVector::Zero(),
                                        hand_, hand_));

        TrajectoryPhase record;
        record.name = phase;
        record.start = start;
        record.end = time_;
        record.armMotion = true;
        record.lowerBound = lowerBound;
        record.blendedCorners = blended;
        record.stoppedCorners = stopped;
        record.timeOptimal = retimed;
        phases_.push_back(record);
        armMotionDuration_ += time_ - start;
        lowerBound_ += lowerBound;
        arm_ = path.back();
        hasState_ = true;
    }

    void TrajectoryBuilder::addHandMotion(const Eigen::VectorXd &from, const Eigen::VectorXd &to, double handSpeed,
                                          const std::string &phase)
    {
        const std::string prefix = phasePrefix(phase);
        if (!hasState_)
            throwError(prefix, "no arm configuration yet: call addArmPath first (a single waypoint sets it)");
        if (from.size() != hand_.size())
            throwError(prefix, "from: expected ", hand_.size(), " values (the size of the current hand), got ",
                       from.size());
        if (to.size() != from.size())
            throwError(prefix, "to: expected ", from.size(), " values (the size of from), got ", to.size());
        requireFinite(from, prefix, "from");
        requireFinite(to, prefix, "to");
        if (!std::isfinite(handSpeed) || !(handSpeed > 0.0))
            throwError(prefix, "handSpeed: expected a finite value > 0 (rad/s), got ", handSpeed);
        const double continuity = std::max(limits_.pathTolerance, kContinuityTolerance);
        const double dh = maxAbsDifference(from, hand_);
        if (dh > continuity)
            throwError(prefix, "from: differs from the current hand by ", dh, " rad (tolerance ", continuity, ")");

        const double travel = maxAbsDifference(to, hand_);
        const double span = travel / handSpeed;
        const double start = time_;
        pieces_.push_back(
            makePiece(start, start + span, arm_, arm_, ArmVector::Zero(), ArmVector::Zero(), hand_, to));
        time_ = start + span;
        hand_ = to;

        TrajectoryPhase record;
        record.name = phase;
        record.start = start;
        record.end = time_;
        record.armMotion = false;
        phases_.push_back(record);
    }

    Trajectory TrajectoryBuilder::build() const
    {
        if (!hasState_)
            throwError("TrajectoryBuilder::build: nothing to build (add an arm path first)");
        Trajectory traj;
        traj.dt = dt_;
        traj.duration = time_;
        traj.armMotionDuration = armMotionDuration_;
        traj.lowerBound = lowerBound_;
        traj.phases = phases_;
        traj.pieces = pieces_;

        const double intervals = time_ > 0.0 ? std::ceil(time_ / dt_ - 1e-9) : 0.0;
        if (intervals + 1.0 > kMaxSamples)
            throwError("TrajectoryBuilder::build: dt: ", dt_, " s would need ", intervals + 1.0, " samples for ",
                       time_, " s (limit ", kMaxSamples, "); increase dt");
        const std::size_t last = static_cast<std::size_t>(std::max(intervals, 0.0));
        traj.points.resize(last + 1);
        std::size_t p = 0;
        for (std::size_t k = 0; k <= last; ++k)
        {
            TrajectoryPoint &point = traj.points[k];
            point.t = static_cast<double>(k) * dt_;
            const double t = k == last ? time_ : std::min(point.t, time_);
            while (p + 1 < pieces_.size() && !(t < pieces_[p].t1))
                ++p;
            detail::evaluatePiece(pieces_[p], t, &point.q, &point.qd, &point.hand);
            if (k == last)
                point.qd.setZero();
        }
        return traj;
    }

    Trajectory timeParameterize(const std::vector<ArmVector> &waypoints, const TrajectoryLimits &limits, double dt)
    {
        TrajectoryBuilder builder(limits, dt);
        builder.addArmPath(waypoints, Eigen::VectorXd(), "path");
        return builder.build();
    }

    Trajectory graspAndLift(const std::vector<ArmVector> &approach, const Eigen::VectorXd &preshape,
                            const Eigen::VectorXd &closed, const std::vector<ArmVector> &lift,
                            const TrajectoryLimits &limits, double handSpeed, double dt)
    {
        TrajectoryBuilder builder(limits, dt);
        builder.addArmPath(approach, preshape, "approach");
        builder.addHandMotion(preshape, closed, handSpeed, "close");
        builder.addArmPath(lift, closed, "lift");
        return builder.build();
    }
}  // namespace ompl_grasp
