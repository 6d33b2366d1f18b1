/* ompl_grasp: the grasped object for the goal region (approach parts, bounds of the real surface, mass centre). */
#include "ompl_grasp/goals/GraspTarget.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <utility>

#include "ompl_grasp/Error.h"

namespace ompl_grasp
{
    namespace
    {
        /** The 13 directions of a 26-DOP: the axes, the face diagonals and the body diagonals (unit). */
        std::array<Eigen::Vector3d, 13> dopDirections()
        {
            std::array<Eigen::Vector3d, 13> u{};
            int k = 0;
            u[k++] = Eigen::Vector3d::UnitX();
            u[k++] = Eigen::Vector3d::UnitY();
            u[k++] = Eigen::Vector3d::UnitZ();
            for (int a = 0; a < 3; ++a)
                for (int s : {1, -1})
                {
                    Eigen::Vector3d d = Eigen::Vector3d::Zero();
                    d[a] = 1.0;
                    d[(a + 1) % 3] = s;
                    u[k++] = d.normalized();
                }
            for (int sy : {1, -1})
                for (int sz : {1, -1})
                    u[k++] = Eigen::Vector3d(1.0, sy, sz).normalized();
            return u;
        }

        /** At most about 300 of \a vertices spanning their hull: the extreme one along each of 300 directions spread
            evenly over the sphere (a Fibonacci lattice); all of them when there are few. The hull of the result lies
            inside theirs, within a few percent of its size. */
        std::vector<Eigen::Vector3d> coarseHull(const std::vector<Eigen::Vector3d> &vertices)
        {
            constexpr int kDirections = 300;
            if (vertices.size() <= static_cast<std::size_t>(kDirections))
                return vertices;
            std::vector<std::size_t> picked;
            const double golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
            for (int k = 0; k < kDirections; ++k)
            {
                const double z = 1.0 - (2.0 * k + 1.0) / kDirections, r = std::sqrt(std::max(0.0, 1.0 - z * z));
                const Eigen::Vector3d d(r * std::cos(golden * k), r * std::sin(golden * k), z);
                std::size_t best = 0;
                for (std::size_t i = 1; i < vertices.size(); ++i)
                    if (d.dot(vertices[i]) > d.dot(vertices[best]))
                        best = i;
                picked.push_back(best);
            }
            std::sort(picked.begin(), picked.end());
            picked.erase(std::unique(picked.begin(), picked.end()), picked.end());
            std::vector<Eigen::Vector3d> out;
            for (std::size_t i : picked)
                out.push_back(vertices[i]);
            return out;
        }

        /** Whether every edge of \a mesh is shared by exactly two triangles (a closed surface). */
        bool isClosed(const TriangleMesh &mesh)
        {
            std::map<std::pair<int, int>, int> edges;
            for (const Eigen::Vector3i &t : mesh.triangles)
                for (int e = 0; e < 3; ++e)
                {
                    const int a = t[e], b = t[(e + 1) % 3];
                    ++edges[{std::min(a, b), std::max(a, b)}];
                }
            for (const auto &kv : edges)
                if (kv.second != 2)
                    return false;
            return true;
        }

        /** Volume centroid of a closed mesh (signed tetrahedra from the first vertex), else the area centroid. */
        Eigen::Vector3d meshCentroid(const TriangleMesh &mesh)
        {
            const Eigen::Vector3d o = mesh.vertices.front();
            double volume = 0.0, area = 0.0;
            Eigen::Vector3d vc = Eigen::Vector3d::Zero(), ac = Eigen::Vector3d::Zero();
            for (const Eigen::Vector3i &t : mesh.triangles)
            {
                const Eigen::Vector3d a = mesh.vertices[t[0]] - o, b = mesh.vertices[t[1]] - o,
                                      c = mesh.vertices[t[2]] - o;
                const double v = a.dot(b.cross(c)) / 6.0;
                volume += v;
                vc += v * (a + b + c) / 4.0;
                const double ar = 0.5 * (b - a).cross(c - a).norm();
                area += ar;
                ac += ar * (a + b + c) / 3.0;
            }
            Eigen::Vector3d lo = mesh.vertices.front(), hi = lo;
            for (const Eigen::Vector3d &v : mesh.vertices)
            {
                lo = lo.cwiseMin(v);
                hi = hi.cwiseMax(v);
            }
            const Eigen::Vector3d ext = hi - lo;
            // a closed surface enclosing at least 1e-6 of its box: the solid's centroid
            if (isClosed(mesh) && std::abs(volume) > 1e-6 * ext.prod())
                return o + vc / volume;
            return o + ac / area;
        }
    }  // namespace

    GraspTargetPtr GraspTarget::create(const SceneObject &object, const AbstractionOptions &abstraction,
                                       const std::string &who)
    {
        if (!object.planes.empty())
            throwError(who, ": target '", object.id, "' is a plane: plane targets are not supported");
        if (!object.primitives.empty() && !object.meshes.empty())
            throwError(who, ": target '", object.id, "' mixes primitives and meshes: give one primitive or meshes only");
        std::shared_ptr<GraspTarget> t(new GraspTarget());
        if (!object.primitives.empty())
        {
            if (object.primitives.size() != 1)
                throwError(who, ": target '", object.id, "' must be a single primitive, it has ",
                           object.primitives.size(), " primitives");
            t->primitive_ = Primitive::create(object.primitives[0].shape);
            const Eigen::Isometry3d &X_WO = object.primitives[0].X_WS;
            t->X_OW_ = X_WO.inverse();
            t->parts_.push_back({t->primitive_, X_WO, 1.0, "primitive"});
            t->com_W_ = X_WO * t->primitive_->centerOfMass();
            t->characteristicLength_ = t->primitive_->characteristicLength();
            t->description_ = t->primitive_->describe();
            return t;
        }
        if (object.meshes.empty())
            throwError(who, ": target '", object.id, "' has no geometry");
        // every mesh of the object in the frame M of the first one
        const Eigen::Isometry3d X_WM = object.meshes[0].X_WM;
        const Eigen::Isometry3d X_MW = X_WM.inverse();
        auto merged = std::make_shared<TriangleMesh>();
        for (const SceneMesh &m : object.meshes)
        {
            if (!m.mesh || m.mesh->triangles.empty())
                throwError(who, ": target '", object.id, "' has an empty mesh");
            const int base = static_cast<int>(merged->vertices.size());
            const Eigen::Isometry3d X = X_MW * m.X_WM;
            for (const Eigen::Vector3d &v : m.mesh->vertices)
                merged->vertices.push_back(X * v);
            for (const Eigen::Vector3i &tri : m.mesh->triangles)
                merged->triangles.push_back(tri + Eigen::Vector3i::Constant(base));
        }
        t->mesh_ = merged;
        Abstraction ab;
        try
        {
            ab = ObjectAbstractor(abstraction).abstract(*merged);
        }
        catch (const Error &e)
        {
            throwError(who, ": target '", object.id, "': ", e.what());
        }
        std::ostringstream desc;
        desc << "mesh of " << merged->triangles.size() << " triangles (abstraction:";
        for (std::size_t k = 0; k < ab.parts.size(); ++k)
        {
            const AbstractionPart &part = ab.parts[k];
            ApproachPart ap;
            ap.weight = std::max<double>(1.0, static_cast<double>(part.pointCount));
            std::ostringstream src;
            src << "abstraction part " << k;
            if (!part.convexPolyhedron)
            {
                ap.primitive = Primitive::create(part.shape);
                ap.X_WP = X_WM * part.X_OP;
                desc << (k ? ";" : "") << " " << ap.primitive->describe();
            }
            else
            {
                // a part no primitive fits: approached as its hull (coarsened: the rules need its shape, the hand
                // closes on the real surface)
                ap.primitive = std::make_shared<ConvexPolyhedronPrimitive>(coarseHull(part.vertices));
                ap.X_WP = X_WM;
                src << " (convex polyhedron)";
                desc << (k ? ";" : "") << " " << ap.primitive->describe();
            }
            ap.source = src.str();
            t->parts_.push_back(std::move(ap));
        }
        desc << ")";
        t->description_ = desc.str();
        t->abstraction_ = std::move(ab);

        // the 26-DOP of the world vertices
        std::vector<Eigen::Vector3d> w;
        w.reserve(merged->vertices.size());
        for (const Eigen::Vector3d &v : merged->vertices)
            w.push_back(X_WM * v);
        for (const Eigen::Vector3d &u : dopDirections())
        {
            double lo = std::numeric_limits<double>::infinity(), hi = -lo;
            for (const Eigen::Vector3d &v : w)
            {
                const double s = u.dot(v);
                lo = std::min(lo, s);
                hi = std::max(hi, s);
            }
            t->dop_.emplace_back(u.x(), u.y(), u.z(), -hi);
            t->dop_.emplace_back(-u.x(), -u.y(), -u.z(), lo);
        }
        t->com_W_ = X_WM * meshCentroid(*merged);
        double r = 0.0;
        for (const Eigen::Vector3d &v : w)
            r = std::max(r, (v - t->com_W_).norm());
        t->characteristicLength_ = r;
        return t;
    }

    double GraspTarget::distanceLowerBound(const Eigen::Vector3d &p_W) const
    {
        if (primitive_)
            return primitive_->distanceLowerBound(X_OW_ * p_W);
        double d = -std::numeric_limits<double>::infinity();
        for (const Eigen::Vector4d &pl : dop_)
            d = std::max(d, pl.head<3>().dot(p_W) + pl[3]);
        return d;
    }

    Eigen::Vector3d GraspTarget::inwardNormal(const Eigen::Vector3d &p_W) const
    {
        if (!primitive_)
            throwError("GraspTarget::inwardNormal: the target is a mesh (its normals come from FCL)");
        Eigen::Vector3d n_O;
        primitive_->closestSurfacePoint(X_OW_ * p_W, &n_O);
        return -(X_OW_.linear().transpose() * n_O);
    }
}  // namespace ompl_grasp
