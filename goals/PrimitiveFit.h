/* ompl_grasp (private): principal frames, least-squares primitive fits and convex hulls for ObjectAbstraction. */
#ifndef OMPL_GRASP_GOALS_PRIMITIVE_FIT_H
#define OMPL_GRASP_GOALS_PRIMITIVE_FIT_H

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ompl_grasp/goals/ObjectAbstraction.h"

namespace ompl_grasp
{
    namespace detail
    {
        /** \brief Principal frame of a point set: axes R (columns, decreasing variance, right-handed), the mean,
            the extents of the points along the axes relative to the mean (lo, hi), the box centre and the size
            (largest extent). */
        struct PrincipalFrame
        {
            Eigen::Matrix3d R{Eigen::Matrix3d::Identity()};
            Eigen::Vector3d mean{Eigen::Vector3d::Zero()};
            Eigen::Vector3d lo{Eigen::Vector3d::Zero()};
            Eigen::Vector3d hi{Eigen::Vector3d::Zero()};
            Eigen::Vector3d centre{Eigen::Vector3d::Zero()};
            Eigen::Vector3d sigma{Eigen::Vector3d::Zero()};  // standard deviations along the axes (decreasing)
            double size{0.0};
        };

        /** \brief PCA of \a points. Throws ompl_grasp::Error prefixed by \a context when the points coincide, are
            collinear or coplanar (standard deviation across below 1e-6 of the largest one, or below 1e-9 m). */
        PrincipalFrame principalFrame(const std::vector<Eigen::Vector3d> &points, const std::string &context);

        /** \brief Fit all seven categories to \a points (LM iterating on \a refinePoints, a subset), errors
            measured on all \a points; one result per category in ShapeType order. \a hullVolume (m^3, 0 if
            unknown) is the volume of the points' convex hull, for the volume term of the score. */
        std::vector<PrimitiveFitResult> fitAllCategories(const std::vector<Eigen::Vector3d> &points,
                                                         const std::vector<Eigen::Vector3d> &refinePoints,
                                                         const PrincipalFrame &frame, double hullVolume,
                                                         const AbstractionOptions &options);

        /** \brief From the distances \a d (|.|, reordered): the RMS without the fraction \a outlierFraction of
            largest ones, and the 95th percentile of all. */
        void distanceStatistics(std::vector<double> &d, double outlierFraction, double &rms, double &p95);

        /** \brief Degrees of freedom of a category (pose and dimensions) used in the selection score. */
        int categoryDof(ShapeType type);

        /** \brief Convex hull (qhull): vertices, outward facet planes (n, offset: n . x + offset = 0) and volume. */
        struct Hull
        {
            bool ok{false};
            std::vector<Eigen::Vector3d> vertices;
            std::vector<Eigen::Vector4d> planes;
            double volume{0.0};
        };

        /** \brief The hull of \a points; ok false when qhull fails (fewer than 4 points, flat input). */
        Hull convexHull(const std::vector<Eigen::Vector3d> &points, bool wantVertices, bool wantPlanes);
    }  // namespace detail
}  // namespace ompl_grasp

#endif
