/* ompl_grasp: time-optimal path parameterisation (TOPP-RA: reachability analysis over a discretised path,
   after Pham & Pham 2018) of a joint-space path under per-joint velocity and acceleration limits. */
#ifndef OMPL_GRASP_OMPL_PLUGINS_TIME_OPTIMAL_H
#define OMPL_GRASP_OMPL_PLUGINS_TIME_OPTIMAL_H

#include <cstddef>
#include <vector>

#include "ompl_grasp/ompl_plugins/TimeParameterization.h"
#include "ompl_grasp/state_spaces/RobotModel.h"

namespace ompl_grasp
{
    /** \brief A joint-space path made of quadratic pieces, q(s) = start + tangent s + curvature s^2 / 2 for the
        piece's own parameter s in [0, length]: straight lines (curvature 0) and parabolic arcs (the corner
        blends of CornerBlending). The path parameter runs over the pieces one after the other, from 0 to
        length().

        Positions are continuous across pieces (within 1e-9 rad). Where the tangent q'(s) jumps between two
        pieces (a real corner of a polyline, or a stop of a blended execution) the motion must be at rest
        (restBefore()); where it is continuous (relative difference <= 1e-6 in the max norm) the path can be
        passed at speed. The units of s are the pieces' choice: arc length (rad) for fromWaypoints(), the time
        (s) of the traced trajectory for fromTrajectoryPieces(). */
    class PathGeometry
    {
    public:
        /** \brief One quadratic piece (rad, rad / unit of s, rad / unit of s^2). */
        struct Piece
        {
            ArmVector start = ArmVector::Zero();
            ArmVector tangent = ArmVector::Zero();
            ArmVector curvature = ArmVector::Zero();
            double length = 0.0;
        };

        PathGeometry() = default;

        /** \brief Throws ompl_grasp::Error naming the field ("PathGeometry: pieces[2].length: ...") if \a pieces
            is empty, a value is not finite, a length is not > 0, a piece has zero tangent and zero curvature
            (it does not move), or a piece does not start where the previous one ends (1e-9 rad). */
        explicit PathGeometry(std::vector<Piece> pieces);

        /** \brief The polyline through \a waypoints (rad): one straight piece per segment, parameterised by arc
            length (unit tangent), consecutive duplicates (closer than 1e-12 rad) dropped; every real corner is a
            rest (collinear segments in the same direction are passed at speed). Throws ompl_grasp::Error if
            there are fewer than 2 distinct waypoints or a value is not finite. */
        static PathGeometry fromWaypoints(const std::vector<ArmVector> &waypoints);

        /** \brief The curve traced by a contiguous list of constant-acceleration trajectory pieces (e.g. the
            transfer of TrajectoryBuilder with CornerBlending): a blend piece (TrajectoryPiece::blend) becomes
            the parabolic arc q0 + v0 s + acc s^2 / 2, s in [0, t1 - t0]; any other moving piece is straight and
            becomes the line q0 -> q1 with the tangent of its faster end velocity. So s is the trajectory's own
            time on blends and cruises, the tangent is continuous wherever the trajectory's velocity is, and the
            stops of the trajectory (rest between two straight pieces of different direction) are rests. Pieces
            that do not move (holds, zero duration) are skipped. Throws as the constructor does (e.g. no piece
            moves). */
        static PathGeometry fromTrajectoryPieces(const std::vector<TrajectoryPiece> &pieces);

        std::size_t size() const
        {
            return pieces_.size();
        }
        const Piece &piece(std::size_t i) const
        {
            return pieces_[i];
        }
        /** \brief Path parameter at the start of piece \a i. */
        double pieceStart(std::size_t i) const
        {
            return starts_[i];
        }
        /** \brief Total parameter length (sum of the pieces' lengths). */
        double length() const
        {
            return starts_.empty() ? 0.0 : starts_.back() + pieces_.back().length;
        }
        /** \brief True when piece \a i > 0 starts with a different tangent than piece i - 1 ends with (the
            motion must be at rest there). */
        bool restBefore(std::size_t i) const
        {
            return rest_[i] != 0;
        }
        /** \brief Position, tangent q'(s) and curvature q''(s) at path parameter \a s (clamped into
            [0, length()]; at a piece boundary the later piece). Null outputs are skipped. Allocates nothing. */
        void evaluate(double s, ArmVector *q, ArmVector *dq, ArmVector *ddq) const;

    private:
        std::vector<Piece> pieces_;
        std::vector<double> starts_;
        std::vector<char> rest_;
    };

    /** \brief Options of computeTimeOptimal(). */
    struct TimeOptimalOptions
    {
        /** \brief Grid points over the whole path (>= 2). They are shared out among the pieces in proportion
            to a lower bound of each piece's traversal time (velocity- and curvature-limited), with at least two
            intervals per piece, so the grid can have more points than this; piece boundaries are grid points. */
        int gridSize = 1000;
        /** \brief Largest deviation (rad, per joint) of the returned constant-acceleration pieces from the path
            on curved pieces (where q(t) is a quartic, not a parabola), finite and > 0. The default is below the
            WAM's encoder resolution. */
        double curveTolerance = 1e-6;

        /** \brief Throws ompl_grasp::Error naming the field ("TimeOptimalOptions.gridSize") if invalid. */
        void validate() const;
    };

    /** \brief The result of computeTimeOptimal(). */
    struct TimeOptimalResult
    {
        /** \brief Grid: path parameter s_i, i = 0 .. N (N + 1 >= gridSize points). */
        std::vector<double> s;
        /** \brief Squared path speed x_i = sdot^2 at s_i (units of s^2 / s^2); 0 at both ends and at rests. */
        std::vector<double> x;
        /** \brief Path acceleration u_i = sddot on [s_i, s_i+1] (constant there), N values. */
        std::vector<double> u;
        /** \brief Duration (s) of the exact reparameterisation q(s(t)): sum of 2 (s_i+1 - s_i) / (sqrt(x_i) +
            sqrt(x_i+1)). */
        double profileDuration = 0.0;
        /** \brief The motion as constant-acceleration pieces from t = 0 (hands empty), contiguous, at rest at
            both ends: exact on straight pieces; on curved ones two pieces per (sub)interval with the exact
            position and velocity at its ends (deviation <= TimeOptimalOptions::curveTolerance). */
        std::vector<TrajectoryPiece> pieces;
        /** \brief Duration (s) of pieces: profileDuration times timeScale. */
        double duration = 0.0;
        /** \brief >= 1: the pieces' times are stretched by this factor when the piecewise-constant
            acceleration on curved pieces would exceed a limit (by rounding or the curve approximation, of the
            order of 1e-5); 1 on straight paths. */
        double timeScale = 1.0;
    };

    /** \brief Time-optimal parameterisation of \a path under the joint velocity and acceleration limits of
        \a limits (TrajectoryLimits::pathTolerance is not used), at rest at both ends and at every
        PathGeometry::restBefore() point (TOPP-RA, Pham & Pham 2018).

        On the grid s_0 .. s_N the path acceleration u_i is constant on each interval and x_i+1 = x_i +
        2 (s_i+1 - s_i) u_i. Constraints per interval (the joint acceleration q'(s) u + q''(s) x is linear in s
        on an interval inside one piece, so requiring it at both ends bounds it everywhere): |q'_j u + q''_j x_i|
        <= a_j at s_i and the same with x_i+1 at s_i+1; velocity |q'_j| sqrt(x) <= v_j with the larger |q'_j| of
        the interval's two ends. A backward pass computes the controllable sets [0, K_i] (the x_i from which
        the end can be reached at rest: each a two-variable LP in (u_i, x_i), solved exactly by eliminating u_i
        between its constraint pairs), a forward pass takes the largest u_i that keeps x_i+1 in its set. The
        result is the time optimum of this discretisation, and the exact reparameterisation respects the
        limits at every s; it converges to the continuous optimum as the grid is refined. O(N) time.

        Throws ompl_grasp::Error for an empty path, invalid limits (TrajectoryLimits::validate) or options. */
    TimeOptimalResult computeTimeOptimal(const PathGeometry &path, const TrajectoryLimits &limits,
                                         const TimeOptimalOptions &options = TimeOptimalOptions());
}  // namespace ompl_grasp

#endif
