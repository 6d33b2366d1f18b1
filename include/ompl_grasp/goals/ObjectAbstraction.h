/* ompl_grasp: abstraction of a real object (triangle mesh or point cloud) into primitives or a convex polyhedron. */
#ifndef OMPL_GRASP_GOALS_OBJECT_ABSTRACTION_H
#define OMPL_GRASP_GOALS_OBJECT_ABSTRACTION_H

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ompl_grasp/validity/Mesh.h"
#include "ompl_grasp/validity/Shape.h"

namespace ompl_grasp
{
    /** \brief Fewest points (after sampling) an abstraction accepts: the largest fit has 9 parameters (pose +
        3 dimensions), 10 points are the least that over-determine it. Fewer is an ompl_grasp::Error. */
    constexpr std::size_t kMinAbstractionPoints = 10;

    /** \brief Settings of ObjectAbstractor. Lengths are in metres; "size" is the object's (or the part's) largest
        extent along its principal axes, the length every error is divided by. See docs/ABSTRACTION.md. */
    struct AbstractionOptions
    {
        /** \brief Points sampled area-uniformly on a mesh surface (>= kMinAbstractionPoints, <= 1e6); a point
            cloud with more points is subsampled to this many (a seeded random subset). */
        std::size_t surfacePoints = 3000;

        /** \brief Points (a seeded random subset of the above, >= kMinAbstractionPoints) the least-squares
            refinement iterates on; rms and p95 are then measured on all surfacePoints. */
        std::size_t refinePoints = 500;

        /** \brief Seed of the ompl::RNG used for sampling and subsampling (same input and seed, same result). */
        std::uint32_t seed = 1;

        /** \brief Levenberg-Marquardt iterations per fit (>= 1, <= 1000). */
        int maxIterations = 30;

        /** \brief Fraction (in [0, 0.5)) of the points farthest from a surface left out of its fitRms (a trimmed
            RMS: scans have stray points); fitP95 is over all points. */
        double outlierFraction = 0.02;

        /** \brief Huber threshold of the refinement as a fraction of the size (> 0; infinity: plain least
            squares): residuals beyond robustScale * size count linearly, so stray points pull the fit little.
            (0.02 was as robust on the benchmark's stray points but made the refinement 1.5-2.3 times slower.) */
        double robustScale = 0.1;

        /** \brief A primitive is accepted when fitRms <= maxRms * size and fitP95 <= maxP95 * size (both > 0,
            finite). Defaults: 2 % and 5 % (a surface with 1 % of size Gaussian noise gives about 1 % and 2 %). */
        double maxRms = 0.02;
        /** \brief See maxRms. */
        double maxP95 = 0.05;

        /** \brief Complexity factor (>= 0, finite) of the selection score
            score = (rms + p95 / 2) / size * (1 + complexityWeight * dof) + volumeWeight * min(excess, 10),
            dof = the category's degrees of freedom (sphere 4, cylinder, capsule and cone 7, truncated cone 8, box
            and ellipsoid 9) and excess = max(0, primitive volume / volume of the points' hull - 1). The first
            term makes the simpler of two equally good fits win (a sphere over an ellipsoid with equal axes, a
            cylinder over a truncated cone with equal radii); the second prefers, among fits that match the
            points equally (a partial view), the one that adds the least unseen volume (a truncated cone whose
            small cap is missing from the data over the cone that extends it to an apex). */
        double complexityWeight = 0.02;
        /** \brief See complexityWeight (>= 0, finite). */
        double volumeWeight = 0.007;

        /** \brief Largest number of parts (>= 1, <= 64) of a non-convex object's decomposition; 1 disables it. */
        int maxParts = 3;

        /** \brief Decomposition parts whose largest extent is below this (m, >= 0) are dropped (too small for
            the hand). The whole object is never dropped. */
        double minPartSize = 0.01;

        /** \brief An object (or part) counts as non-convex, and is split when no primitive fits it, when more
            than this fraction (in (0, 1)) of its points lies deeper than concavityDepth * size inside the convex
            hull of its points. */
        double concavityFraction = 0.03;
        /** \brief See concavityFraction (> 0, finite). */
        double concavityDepth = 0.05;

        /** \brief A split is kept when the pooled rms of the two halves is below splitGain (in (0, 1]) times the
            rms of the best single fit of the whole. */
        double splitGain = 0.7;

        /** \brief Cut positions tried per axis (principal axes and the box fit's axes) when splitting (>= 1, <= 100), evenly spread over
            10 %..90 % of the extent (ranked by the summed box volumes of the two sides, the best three decided by
            their summed hull volumes). */
        int cutPositions = 40;

        /** \brief Throws ompl_grasp::Error naming the field if a value is out of range. */
        void validate() const;
    };

    /** \brief One fitted primitive: shape, pose and its errors on the points it was fitted to. */
    struct PrimitiveFitResult
    {
        /** \brief Type and dimensions (m) in the part frame P (ShapeType conventions: centred, axis along z). */
        ShapeSpec shape;
        /** \brief Pose of P in the object frame O. */
        Eigen::Isometry3d X_OP{Eigen::Isometry3d::Identity()};
        /** \brief RMS of the exact signed distance of the points to the surface (m), without the
            AbstractionOptions::outlierFraction farthest points. */
        double fitRms{0.0};
        /** \brief 95th percentile of |signed distance| (m). */
        double fitP95{0.0};
        /** \brief The selection score (dimensionless, lower is better; see AbstractionOptions::complexityWeight). */
        double score{0.0};
        /** \brief Whether the fit is within the tolerance (AbstractionOptions::maxRms and maxP95). */
        bool withinTolerance{false};
    };

    /** \brief One part of an abstraction: a primitive, or a convex polyhedron when no primitive fits. */
    struct AbstractionPart
    {
        /** \brief True: the part is the convex polyhedron \a vertices (shape is then of type ConvexPolyhedron with
            the same vertices); false: a primitive. */
        bool convexPolyhedron{false};
        /** \brief The primitive (type and dimensions in m, frame P), or the polyhedron. */
        ShapeSpec shape;
        /** \brief Pose of P in the object frame O (identity for a polyhedron, whose vertices are in O). */
        Eigen::Isometry3d X_OP{Eigen::Isometry3d::Identity()};
        /** \brief Vertices of the convex hull of the part's points in O (m), for a polyhedron part. */
        std::vector<Eigen::Vector3d> vertices;
        /** \brief RMS (trimmed, see AbstractionOptions::outlierFraction) and 95th percentile of the distance of the
            part's points to its surface (m). */
        double fitRms{0.0};
        /** \brief See fitRms. */
        double fitP95{0.0};
        /** \brief The part's size: largest extent of its points along their principal axes (m). */
        double size{0.0};
        /** \brief Number of sampled points assigned to the part. */
        std::size_t pointCount{0};
        /** \brief Best fit of each of the seven categories to the part's points, in ShapeType order. */
        std::vector<PrimitiveFitResult> candidates;
    };

    /** \brief The result of ObjectAbstractor::abstract(). Frames: everything in the object frame O of the input. */
    struct Abstraction
    {
        /** \brief One or more parts (one unless the object is non-convex and the decomposition helped). */
        std::vector<AbstractionPart> parts;
        /** \brief Vertices of the convex hull of the object (of the mesh vertices, or of all cloud points) (m). */
        std::vector<Eigen::Vector3d> hullVertices;
        /** \brief Best fit of each category to the whole object, in ShapeType order (the abstraction's
            "candidates": every category tried with its errors and score). */
        std::vector<PrimitiveFitResult> candidates;
        /** \brief Size of the whole object (m): largest extent along its principal axes. */
        double size{0.0};
        /** \brief Number of points sampled (mesh) or used (cloud). */
        std::size_t pointCount{0};
        /** \brief Wall time of abstract() (s). */
        double time{0.0};
    };

    /** \brief Abstracts a real object into one of Yamanobe & Nagata's seven primitive categories, a small
        decomposition of primitives (non-convex objects), or its convex hull.

        Method (docs/ABSTRACTION.md): points (area-uniform samples of a mesh surface, or the cloud) get a principal
        frame (PCA); every category is initialised from it (each principal axis tried as the axis of revolution),
        refined by Levenberg-Marquardt on the exact distances of Primitive (pose and dimensions), and scored by the
        size-normalised, complexity-weighted error plus a volume term (AbstractionOptions::complexityWeight). The
        best category is taken when within tolerance (maxRms, maxP95); otherwise a non-convex object is split by a
        plane normal to a principal axis (or an axis of its box fit) that makes the two halves' hulls small, recursively (Goldfeder-style, the
        worst part first, up to maxParts, a split kept only when it lowers the error by splitGain), and what still
        fits nothing becomes its convex hull.

        Immutable after construction: abstract() is const and may be called from several threads. */
    class ObjectAbstractor
    {
    public:
        /** \brief Throws ompl_grasp::Error if \a options is invalid. */
        explicit ObjectAbstractor(AbstractionOptions options = AbstractionOptions());

        /** \brief The settings in use. */
        const AbstractionOptions &options() const
        {
            return options_;
        }

        /** \brief Abstract a mesh (frame O, m). Throws ompl_grasp::Error for no vertices or triangles, more than
            kMaxMeshTriangles triangles, NaN/inf vertices, triangle indices out of range or repeated in a triangle,
            zero surface area, or degenerate geometry: all sampled points coincide, are collinear or coplanar (the
            spread across, a principal standard deviation, below 1e-6 of the largest one or below 1e-9 m; a thin
            but not flat object, e.g. a sheet 1 mm thick, is accepted and comes out as a thin box). */
        Abstraction abstract(const TriangleMesh &mesh) const;

        /** \brief Abstract a point cloud (frame O, m; normals are not used). Throws ompl_grasp::Error for fewer
            than kMinAbstractionPoints points, NaN/inf points, or coincident, collinear or coplanar points (as for
            a mesh). */
        Abstraction abstract(const PointCloud &cloud) const;

    private:
        Abstraction run(std::vector<Eigen::Vector3d> points, std::vector<Eigen::Vector3d> hullPoints,
                        const char *what) const;

        AbstractionOptions options_;
    };

    /** \brief Convenience: ObjectAbstractor(options).abstract(mesh). */
    Abstraction abstractObject(const TriangleMesh &mesh, const AbstractionOptions &options = AbstractionOptions());

    /** \brief Convenience: ObjectAbstractor(options).abstract(cloud). */
    Abstraction abstractObject(const PointCloud &cloud, const AbstractionOptions &options = AbstractionOptions());
}  // namespace ompl_grasp

#endif
