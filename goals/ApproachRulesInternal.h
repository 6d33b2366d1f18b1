/* ompl_grasp: the parts of ApproachRules shared by the rule files (not installed). */
#ifndef OMPL_GRASP_GOALS_APPROACH_RULES_INTERNAL_H
#define OMPL_GRASP_GOALS_APPROACH_RULES_INTERNAL_H

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/goals/ApproachRules.h"

namespace ompl_grasp
{
    namespace detail
    {
        /* Unit directions of the 3x3x3 lattice: faces (one non-zero coordinate), edges (two), corners (three). */
        inline std::vector<Eigen::Vector3d> directionSet(int count)
        {
            std::vector<Eigen::Vector3d> dirs;
            for (int nonZero = 1; nonZero <= 3; ++nonZero)
            {
                if ((nonZero == 2 && count < 26) || (nonZero == 3 && count < 14))
                    continue;
                for (int i = -1; i <= 1; ++i)
                    for (int j = -1; j <= 1; ++j)
                        for (int k = -1; k <= 1; ++k)
                            if ((i != 0) + (j != 0) + (k != 0) == nonZero)
                                dirs.push_back(Eigen::Vector3d(i, j, k).normalized());
            }
            return dirs;
        }

        /* Rotation with columns (x, y, z): z given (unit), x = xHint made orthogonal to z, y = z cross x. */
        inline Eigen::Matrix3d frameFromZX(const Eigen::Vector3d &z, const Eigen::Vector3d &xHint)
        {
            const Eigen::Vector3d x = (xHint - xHint.dot(z) * z).normalized();
            Eigen::Matrix3d R;
            R.col(0) = x;
            R.col(1) = z.cross(x);
            R.col(2) = z;
            return R;
        }

        /* The share (m) of one of \a jitters kinds of jitter that move the open spread-0 fingers across an object of
           \a width (offset across, tilt, roll) in the gap each finger has beyond ApproachOptions::fingerClearance on
           both sides of it; 0 when the object leaves less than that clearance but at least kStraddleGap (it is
           approached along the rule's nominal frame: with the full jitter a finger usually landed on it,
           bench/size_sweep). Negative when the object leaves less than kStraddleGap: then the first finger that
           touches it ends the slide, and the jitter is not limited. */
        inline double jitterBudget(double width, int jitters, const ApproachOptions &o)
        {
            // below 1 mm (the IK tolerance) per side the straddling fingers graze the object between the checked
            // states of the joint-space approach
            constexpr double kStraddleGap = 1e-3;
            const double b = (0.5 * (o.hand->aperture - width) - o.fingerClearance) / jitters;
            return b < 0.0 && width <= o.hand->aperture - 2.0 * kStraddleGap ? 0.0 : b;
        }

        /* Largest offset across the closing direction (G x) of a target point on an object of \a width, one of
           \a jitters kinds. */
        inline double acrossOffsetLimit(double width, int jitters, const ApproachOptions &o)
        {
            const double b = jitterBudget(width, jitters, o);
            return b >= 0.0 ? std::min(o.maxSurfaceOffset, b) : o.maxSurfaceOffset;
        }

        /** \brief Target point p_OT on the surface and orientation R_OG of the grasp frame before jitter, and what the
            open spread-0 fingers straddle there (for the jitter limits, see ApproachRules::sample()). */
        struct NominalFrame
        {
            Eigen::Vector3d p_OT;
            Eigen::Matrix3d R_OG;
            /** Width (m) of the object across G x between the fingers; <= 0: nothing straddled (circle preshape). */
            double width{0.0};
            /** Depth (m) along G z from the target point to where the object is widest: a tilt by a shifts the fingers
                by about lever sin(a) against it. */
            double lever{0.0};
            /** Extent (m) of the object along G y at the target (infinity: longer than the fingers' band), which a roll
                about G z turns into the closing direction; 0: a roll does not change the width (a ball, a cap). */
            double rollSpan{0.0};
            /** Kinds of jitter (1-3) that share the gap: the tilt, the roll unless rollSpan is 0, the offset across
                where the rule has one. */
            int jitters{1};
        };

        /** \brief One approach rule: a deterministic base set and a sampler of its continuous parameters. */
        class ApproachRule
        {
        public:
            ApproachRule(std::string name, double weight, double spread, bool anyRoll)
              : name_(std::move(name)), weight_(weight), spread_(spread), anyRoll_(anyRoll)
            {
            }
            virtual ~ApproachRule() = default;

            /** \brief Draw a nominal frame (only called on feasible rules). */
            virtual void sample(ompl::RNG &rng, NominalFrame &frame) const = 0;

            const std::vector<NominalFrame> &baseFrames() const
            {
                return base_;
            }
            bool feasible() const
            {
                return !base_.empty();
            }
            const std::string &name() const
            {
                return name_;
            }
            double defaultWeight() const
            {
                return weight_;
            }
            double spread() const
            {
                return spread_;
            }
            bool anyRoll() const
            {
                return anyRoll_;
            }

        protected:
            static bool flip(ompl::RNG &rng)
            {
                return rng.uniform01() < 0.5;
            }

            std::vector<NominalFrame> base_;

        private:
            std::string name_;
            double weight_, spread_;
            bool anyRoll_;
        };


        /** \brief Appends the rules of a convex polyhedron (see ApproachRules) to \a rules: \a aperture and
            \a circleAperture are the widest objects the spread-0 and the circle preshapes take. */
        void addPolyhedronRules(std::vector<std::shared_ptr<const ApproachRule>> &rules,
                                std::shared_ptr<const ConvexPolyhedronPrimitive> polyhedron, const ApproachOptions &options,
                                double aperture, double circleAperture);
    }  // namespace detail
}  // namespace ompl_grasp

#endif
