/* ompl_grasp: object abstraction (input checks, sampling, category choice, decomposition, hull fallback). */
#include "ompl_grasp/goals/ObjectAbstraction.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

#include <ompl/util/RandomNumbers.h>

#include "PrimitiveFit.h"
#include "ompl_grasp/Error.h"

namespace ompl_grasp
{
    namespace
    {
        void checkRange(const char *field, double value, double lower, bool lowerInclusive, double upper,
                        bool upperInclusive)
        {
            if (!std::isfinite(value) || value < lower || (!lowerInclusive && value == lower) || value > upper ||
                (!upperInclusive && value == upper))
                throwError("AbstractionOptions.", field, " must be finite and in ", lowerInclusive ? "[" : "(",
                           lower, ", ", upper, upperInclusive ? "]" : ")", ", got ", value);
        }

        constexpr double kInf = std::numeric_limits<double>::infinity();

        /** A node of the decomposition: its points, the points its hull is built from, and its fits. */
        struct Node
        {
            std::vector<Eigen::Vector3d> points;      // samples (random order)
            std::vector<Eigen::Vector3d> hullPoints;  // mesh vertices or cloud points on this side
            detail::PrincipalFrame frame;
            std::vector<PrimitiveFitResult> fits;
            int best{-1};
            bool ok{false};     // the best primitive is within tolerance
            double rms{kInf};   // rms of the representation (the best primitive if ok, else the hull)
            double p95{kInf};
            bool hullDone{false};
            detail::Hull hull;  // of hullPoints, when the representation is the hull
            bool splittable{true};
        };

        /** Every k-th point so that at most \a count remain (the points are in random order). */
        std::vector<Eigen::Vector3d> strided(const std::vector<Eigen::Vector3d> &points, std::size_t count)
        {
            if (points.size() <= count)
                return points;
            std::vector<Eigen::Vector3d> out;
            out.reserve(count);
            const double step = static_cast<double>(points.size()) / static_cast<double>(count);
            for (std::size_t i = 0; i < count; ++i)
                out.push_back(points[static_cast<std::size_t>(i * step)]);
            return out;
        }

        /** Depth of \a p inside a hull given by its outward planes (>= 0 up to rounding; |.| outside). */
        double hullDepth(const std::vector<Eigen::Vector4d> &planes, const Eigen::Vector3d &p)
        {
            double depth = kInf;
            for (const auto &pl : planes)
                depth = std::min(depth, -(pl.head<3>().dot(p) + pl[3]));
            return std::abs(depth);
        }

        /** Fits of a node; throws (via principalFrame) for degenerate point sets. */
        void fitNode(Node &node, const AbstractionOptions &options, const std::string &context)
        {
            node.frame = detail::principalFrame(node.points, context);
            const std::vector<Eigen::Vector3d> refinePoints = strided(node.points, options.refinePoints);
            const detail::Hull hull = detail::convexHull(refinePoints, false, false);
            node.fits = detail::fitAllCategories(node.points, refinePoints, node.frame, hull.ok ? hull.volume : 0.0,
                                                 options);
            node.best = 0;
            for (int i = 1; i < static_cast<int>(node.fits.size()); ++i)
                if (node.fits[i].score < node.fits[node.best].score)
                    node.best = i;
            node.ok = node.fits[node.best].withinTolerance;
            if (node.ok)
            {
                node.rms = node.fits[node.best].fitRms;
                node.p95 = node.fits[node.best].fitP95;
            }
        }

        /** The hull of a node's hull points (of its samples if that fails). */
        void computeHull(Node &node)
        {
            if (node.hullDone)
                return;
            node.hullDone = true;
            node.hull = detail::convexHull(node.hullPoints, true, true);
            if (!node.hull.ok)
                node.hull = detail::convexHull(node.points, true, true);
        }

        /** The error of a node's representation: its best primitive when that is within tolerance, else its hull
            (the distances of its points to the hull's surface, measured once, lazily). */
        void represent(Node &node, const AbstractionOptions &options)
        {
            if (node.ok || node.rms < kInf)
                return;
            computeHull(node);
            if (!node.hull.ok)
            {
                node.rms = node.fits[node.best].fitRms;
                node.p95 = node.fits[node.best].fitP95;
                return;
            }
            // the distance to a hull with F facets costs F per point: measure on a subset if F is large
            const std::size_t budget = 20000000;
            const std::size_t facets = std::max<std::size_t>(node.hull.planes.size(), 1);
            const std::size_t count = std::max<std::size_t>(kMinAbstractionPoints, budget / facets);
            const std::vector<Eigen::Vector3d> sample = strided(node.points, count);
            std::vector<double> d(sample.size());
            for (std::size_t i = 0; i < sample.size(); ++i)
                d[i] = hullDepth(node.hull.planes, sample[i]);
            detail::distanceStatistics(d, options.outlierFraction, node.rms, node.p95);
        }

        /** Whether more than concavityFraction of the points lie deeper than concavityDepth * size inside the
            hull of (a subset of) the points. */
        bool isNonConvex(const Node &node, const AbstractionOptions &options)
        {
            const detail::Hull hull = detail::convexHull(strided(node.points, options.refinePoints), false, true);
            if (!hull.ok)
                return false;
            const std::vector<Eigen::Vector3d> sample = strided(node.points, 1000);
            const double depth = options.concavityDepth * node.frame.size;
            std::size_t deep = 0;
            for (const auto &p : sample)
                if (hullDepth(hull.planes, p) > depth)
                    ++deep;
            return static_cast<double>(deep) > options.concavityFraction * static_cast<double>(sample.size());
        }

        /** The cutting plane (normal n, n . p < offset on the first side) normal to an axis of the principal frame
            or of the best box fit's frame (the box aligns with an L's outer faces where the principal axes run
            diagonally) that minimises the summed hull volumes of the two sides; false if no cut leaves enough
            points on both. Every axis and cut position is ranked by the summed volumes of the two sides' boxes in
            that frame (prefix extents: linear after one sort per axis); the best three are decided by the summed
            volumes of the two sides' convex hulls (qhull on a subset). */
        bool bestCut(const Node &node, const AbstractionOptions &options, Eigen::Vector3d &normal, double &offset)
        {
            struct Cut
            {
                double boxVolume;
                Eigen::Vector3d axis;  // unit, world of the node's points
                double position;       // along the axis, relative to the mean
            };
            std::vector<Cut> cuts;
            const std::size_t n = node.points.size();
            const std::size_t minSide = std::max<std::size_t>(kMinAbstractionPoints, n / 50);
            std::vector<Eigen::Matrix3d> frames{node.frame.R};
            const auto boxFit = static_cast<std::size_t>(ShapeType::Box);
            if (node.fits.size() > boxFit)
                frames.push_back(node.fits[boxFit].X_OP.linear());
            std::vector<Eigen::Vector3d> local(n);
            std::vector<Eigen::Vector3d> sorted(n), prefixLo(n), prefixHi(n), suffixLo(n), suffixHi(n);
            for (const Eigen::Matrix3d &R : frames)
            {
                for (std::size_t i = 0; i < n; ++i)
                    local[i] = R.transpose() * (node.points[i] - node.frame.mean);
                for (int k = 0; k < 3; ++k)
                {
                    sorted = local;
                    std::sort(sorted.begin(), sorted.end(),
                              [k](const Eigen::Vector3d &a, const Eigen::Vector3d &b) { return a[k] < b[k]; });
                    for (std::size_t i = 0; i < n; ++i)
                    {
                        prefixLo[i] = i == 0 ? sorted[i] : prefixLo[i - 1].cwiseMin(sorted[i]);
                        prefixHi[i] = i == 0 ? sorted[i] : prefixHi[i - 1].cwiseMax(sorted[i]);
                        const std::size_t j = n - 1 - i;
                        suffixLo[j] = i == 0 ? sorted[j] : suffixLo[j + 1].cwiseMin(sorted[j]);
                        suffixHi[j] = i == 0 ? sorted[j] : suffixHi[j + 1].cwiseMax(sorted[j]);
                    }
                    const double lo = sorted.front()[k], hi = sorted.back()[k];
                    for (int j = 0; j < options.cutPositions; ++j)
                    {
                        const double f = options.cutPositions == 1
                                             ? 0.5
                                             : 0.1 + 0.8 * j / static_cast<double>(options.cutPositions - 1);
                        const double s = lo + f * (hi - lo);
                        // first index on the far side
                        const auto split = static_cast<std::size_t>(
                            std::lower_bound(sorted.begin(), sorted.end(), s,
                                             [k](const Eigen::Vector3d &a, double v) { return a[k] < v; }) -
                            sorted.begin());
                        if (split < minSide || n - split < minSide)
                            continue;
                        const double va = (prefixHi[split - 1] - prefixLo[split - 1]).prod();
                        const double vb = (suffixHi[split] - suffixLo[split]).prod();
                        cuts.push_back({va + vb, R.col(k), s});
                    }
                }
            }
            if (cuts.empty())
                return false;
            const std::size_t keep = std::min<std::size_t>(3, cuts.size());
            std::partial_sort(cuts.begin(), cuts.begin() + static_cast<std::ptrdiff_t>(keep), cuts.end(),
                              [](const Cut &a, const Cut &b) { return a.boxVolume < b.boxVolume; });
            const std::vector<Eigen::Vector3d> sample = strided(node.points, options.refinePoints);
            double bestVolume = kInf;
            std::vector<Eigen::Vector3d> a, b;
            for (std::size_t c = 0; c < keep; ++c)
            {
                const Eigen::Vector3d &axis = cuts[c].axis;
                a.clear();
                b.clear();
                for (const auto &p : sample)
                    ((p - node.frame.mean).dot(axis) < cuts[c].position ? a : b).push_back(p);
                const detail::Hull ha = detail::convexHull(a, false, false);
                const detail::Hull hb = detail::convexHull(b, false, false);
                // a side too thin for a hull has (nearly) no volume
                const double volume = (ha.ok ? ha.volume : 0.0) + (hb.ok ? hb.volume : 0.0);
                if (volume < bestVolume)
                {
                    bestVolume = volume;
                    normal = axis;
                    offset = cuts[c].position + axis.dot(node.frame.mean);
                }
            }
            return bestVolume < kInf;
        }

        AbstractionPart makePart(Node &node, const AbstractionOptions &options)
        {
            AbstractionPart part;
            part.size = node.frame.size;
            part.pointCount = node.points.size();
            part.candidates = node.fits;
            if (!node.ok)
                represent(node, options);
            if (node.ok || !node.hull.ok)
            {
                // within tolerance, or (qhull failed on both point sets, not seen: the points are known not to be
                // flat) the best primitive regardless
                const PrimitiveFitResult &b = node.fits[node.best];
                part.shape = b.shape;
                part.X_OP = b.X_OP;
            }
            else
            {
                part.convexPolyhedron = true;
                part.vertices = node.hull.vertices;
                part.shape.type = ShapeType::ConvexPolyhedron;
                part.shape.dimensions.clear();
                part.shape.vertices = node.hull.vertices;
            }
            part.fitRms = node.rms;
            part.fitP95 = node.p95;
            return part;
        }

        bool allFinite(const std::vector<Eigen::Vector3d> &v, const char *what, const char *name)
        {
            for (std::size_t i = 0; i < v.size(); ++i)
                if (!v[i].allFinite())
                    throwError("ObjectAbstractor: ", what, " ", name, "[", i, "] is not finite (", v[i].transpose(),
                               ")");
            return true;
        }
    }  // namespace

    void AbstractionOptions::validate() const
    {
        if (surfacePoints < kMinAbstractionPoints || surfacePoints > 1000000)
            throwError("AbstractionOptions.surfacePoints must be in [", kMinAbstractionPoints, ", 1000000], got ",
                       surfacePoints);
        if (refinePoints < kMinAbstractionPoints)
            throwError("AbstractionOptions.refinePoints must be >= ", kMinAbstractionPoints, ", got ", refinePoints);
        if (maxIterations < 1 || maxIterations > 1000)
            throwError("AbstractionOptions.maxIterations must be in [1, 1000], got ", maxIterations);
        checkRange("maxRms", maxRms, 0.0, false, kInf, false);
        checkRange("maxP95", maxP95, 0.0, false, kInf, false);
        checkRange("complexityWeight", complexityWeight, 0.0, true, kInf, false);
        checkRange("volumeWeight", volumeWeight, 0.0, true, kInf, false);
        checkRange("outlierFraction", outlierFraction, 0.0, true, 0.5, false);
        if (std::isnan(robustScale) || robustScale <= 0.0)
            throwError("AbstractionOptions.robustScale must be > 0 (infinity: plain least squares), got ", robustScale);
        if (maxParts < 1 || maxParts > 64)
            throwError("AbstractionOptions.maxParts must be in [1, 64], got ", maxParts);
        checkRange("minPartSize", minPartSize, 0.0, true, kInf, false);
        checkRange("concavityFraction", concavityFraction, 0.0, false, 1.0, false);
        checkRange("concavityDepth", concavityDepth, 0.0, false, kInf, false);
        checkRange("splitGain", splitGain, 0.0, false, 1.0, true);
        if (cutPositions < 1 || cutPositions > 100)
            throwError("AbstractionOptions.cutPositions must be in [1, 100], got ", cutPositions);
    }

    ObjectAbstractor::ObjectAbstractor(AbstractionOptions options) : options_(std::move(options))
    {
        options_.validate();
    }

    Abstraction ObjectAbstractor::abstract(const TriangleMesh &mesh) const
    {
        const auto start = std::chrono::steady_clock::now();
        if (mesh.vertices.empty())
            throwError("ObjectAbstractor: mesh has no vertices");
        if (mesh.triangles.empty())
            throwError("ObjectAbstractor: mesh has no triangles");
        if (mesh.triangles.size() > kMaxMeshTriangles)
            throwError("ObjectAbstractor: mesh has ", mesh.triangles.size(), " triangles, more than the limit of ",
                       kMaxMeshTriangles);
        allFinite(mesh.vertices, "mesh", "vertices");
        const auto n = static_cast<long long>(mesh.vertices.size());
        std::vector<char> used(mesh.vertices.size(), 0);
        std::vector<double> cdf(mesh.triangles.size());
        double area = 0.0;
        for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
        {
            const Eigen::Vector3i &tri = mesh.triangles[t];
            for (int j = 0; j < 3; ++j)
                if (tri[j] < 0 || tri[j] >= n)
                    throwError("ObjectAbstractor: mesh triangles[", t, "] index ", j, " is ", tri[j],
                               ", out of range (", n, " vertices)");
            if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
                throwError("ObjectAbstractor: mesh triangles[", t, "] repeats a vertex (", tri.transpose(), ")");
            const Eigen::Vector3d &a = mesh.vertices[tri[0]], &b = mesh.vertices[tri[1]], &c = mesh.vertices[tri[2]];
            area += 0.5 * (b - a).cross(c - a).norm();
            cdf[t] = area;
            used[tri[0]] = used[tri[1]] = used[tri[2]] = 1;
        }
        if (!(area > 0.0))
            throwError("ObjectAbstractor: degenerate mesh: zero surface area");
        ompl::RNG rng(options_.seed);
        std::vector<Eigen::Vector3d> points;
        points.reserve(options_.surfacePoints);
        for (std::size_t i = 0; i < options_.surfacePoints; ++i)
        {
            const double u = rng.uniformReal(0.0, area);
            const auto it = std::upper_bound(cdf.begin(), cdf.end(), u);
            const std::size_t t = std::min<std::size_t>(static_cast<std::size_t>(it - cdf.begin()), cdf.size() - 1);
            const Eigen::Vector3i &tri = mesh.triangles[t];
            // uniform in the triangle: sqrt trick on two uniforms
            const double r1 = std::sqrt(rng.uniform01()), r2 = rng.uniform01();
            points.push_back((1.0 - r1) * mesh.vertices[tri[0]] + r1 * (1.0 - r2) * mesh.vertices[tri[1]] +
                             r1 * r2 * mesh.vertices[tri[2]]);
        }
        std::vector<Eigen::Vector3d> hullPoints;
        hullPoints.reserve(mesh.vertices.size());
        for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
            if (used[i])
                hullPoints.push_back(mesh.vertices[i]);
        Abstraction result = run(std::move(points), std::move(hullPoints), "ObjectAbstractor: mesh");
        result.time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return result;
    }

    Abstraction ObjectAbstractor::abstract(const PointCloud &cloud) const
    {
        const auto start = std::chrono::steady_clock::now();
        if (cloud.points.size() < kMinAbstractionPoints)
            throwError("ObjectAbstractor: point cloud has ", cloud.points.size(), " points, a fit needs at least ",
                       kMinAbstractionPoints);
        allFinite(cloud.points, "point cloud", "points");
        // a seeded random order (partial Fisher-Yates), truncated to surfacePoints
        std::vector<Eigen::Vector3d> points = cloud.points;
        ompl::RNG rng(options_.seed);
        const std::size_t keep = std::min(points.size(), options_.surfacePoints);
        for (std::size_t i = 0; i < keep; ++i)
        {
            const auto j = static_cast<std::size_t>(
                rng.uniformInt(static_cast<int>(i), static_cast<int>(points.size() - 1)));
            std::swap(points[i], points[j]);
        }
        points.resize(keep);
        Abstraction result = run(std::move(points), cloud.points, "ObjectAbstractor: point cloud");
        result.time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return result;
    }

    Abstraction ObjectAbstractor::run(std::vector<Eigen::Vector3d> points, std::vector<Eigen::Vector3d> hullPoints,
                                      const char *what) const
    {
        Abstraction result;
        result.pointCount = points.size();
        std::vector<Node> leaves(1);
        leaves[0].points = std::move(points);
        leaves[0].hullPoints = std::move(hullPoints);
        fitNode(leaves[0], options_, what);  // throws for degenerate input
        result.size = leaves[0].frame.size;
        result.candidates = leaves[0].fits;
        computeHull(leaves[0]);
        result.hullVertices = leaves[0].hull.vertices;

        // Goldfeder-style greedy decomposition: split the worst-fitting non-convex leaf while it helps
        while (static_cast<int>(leaves.size()) < options_.maxParts)
        {
            int worst = -1;
            for (int i = 0; i < static_cast<int>(leaves.size()); ++i)
                if (!leaves[i].ok && leaves[i].splittable &&
                    (worst < 0 || leaves[i].fits[leaves[i].best].score > leaves[worst].fits[leaves[worst].best].score))
                    worst = i;
            if (worst < 0)
                break;
            Node &node = leaves[worst];
            node.splittable = false;
            Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
            double offset = 0.0;
            if (!isNonConvex(node, options_) || !bestCut(node, options_, normal, offset))
                continue;
            Node a, b;
            for (const auto &p : node.points)
                (p.dot(normal) < offset ? a : b).points.push_back(p);
            for (const auto &p : node.hullPoints)
                (p.dot(normal) < offset ? a : b).hullPoints.push_back(p);
            if (a.points.size() < kMinAbstractionPoints || b.points.size() < kMinAbstractionPoints)
                continue;
            try
            {
                fitNode(a, options_, what);
                fitNode(b, options_, what);
            }
            catch (const Error &)
            {
                continue;  // a flat side: keep the node whole
            }
            represent(a, options_);
            represent(b, options_);
            const double na = static_cast<double>(a.points.size()), nb = static_cast<double>(b.points.size());
            const double pooled = std::sqrt((na * a.rms * a.rms + nb * b.rms * b.rms) / (na + nb));
            const double parent = node.fits[node.best].fitRms;
            if (!(pooled < options_.splitGain * parent))
                continue;
            leaves[worst] = std::move(a);
            leaves.push_back(std::move(b));
        }

        // parts too small for the hand are dropped (never all of them)
        std::size_t largest = 0;
        for (std::size_t i = 1; i < leaves.size(); ++i)
            if (leaves[i].frame.size > leaves[largest].frame.size)
                largest = i;
        for (std::size_t i = 0; i < leaves.size(); ++i)
            if (i == largest || leaves.size() == 1 || leaves[i].frame.size >= options_.minPartSize)
                result.parts.push_back(makePart(leaves[i], options_));
        return result;
    }

    Abstraction abstractObject(const TriangleMesh &mesh, const AbstractionOptions &options)
    {
        return ObjectAbstractor(options).abstract(mesh);
    }

    Abstraction abstractObject(const PointCloud &cloud, const AbstractionOptions &options)
    {
        return ObjectAbstractor(options).abstract(cloud);
    }
}  // namespace ompl_grasp
