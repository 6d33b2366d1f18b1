/* ompl_grasp: the convex polyhedron primitive (a hull of points) with exact surface queries. */
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/goals/Primitive.h"
#include "ompl_grasp/validity/Mesh.h"

namespace ompl_grasp
{
    namespace
    {
        constexpr double kInf = std::numeric_limits<double>::infinity();

        ShapeSpec polyhedronSpec(std::vector<Eigen::Vector3d> vertices)
        {
            ShapeSpec s;
            s.type = ShapeType::ConvexPolyhedron;
            s.vertices = std::move(vertices);
            return s;
        }

        /* Closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection, 5.1.5: the Voronoi
           regions of the vertices, then the edges, then the interior). */
        Eigen::Vector3d closestOnTriangle(const Eigen::Vector3d &p, const Eigen::Vector3d &a, const Eigen::Vector3d &b,
                                          const Eigen::Vector3d &c)
        {
            const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
            const double d1 = ab.dot(ap), d2 = ac.dot(ap);
            if (d1 <= 0.0 && d2 <= 0.0)
                return a;
            const Eigen::Vector3d bp = p - b;
            const double d3 = ab.dot(bp), d4 = ac.dot(bp);
            if (d3 >= 0.0 && d4 <= d3)
                return b;
            const double vc = d1 * d4 - d3 * d2;
            if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
                return a + (d1 / (d1 - d3)) * ab;
            const Eigen::Vector3d cp = p - c;
            const double d5 = ab.dot(cp), d6 = ac.dot(cp);
            if (d6 >= 0.0 && d5 <= d6)
                return c;
            const double vb = d5 * d2 - d1 * d6;
            if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
                return a + (d2 / (d2 - d6)) * ac;
            const double va = d3 * d6 - d5 * d4;
            if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
                return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
            const double denom = 1.0 / (va + vb + vc);
            return a + ab * (vb * denom) + ac * (vc * denom);
        }
    }  // namespace

    ConvexPolyhedronPrimitive::ConvexPolyhedronPrimitive(std::vector<Eigen::Vector3d> vertices)
      : Primitive(polyhedronSpec(std::move(vertices)), "ConvexPolyhedronPrimitive")
    {
        const TriangleMesh hull = convexHullMesh(spec().vertices, "ConvexPolyhedronPrimitive");
        hullVertices_ = hull.vertices;
        triangles_ = hull.triangles;
        const double size = boundingRadius() > 0.0 ? boundingRadius() : 1.0;

        // merge coplanar triangles into faces (qhull's triangulation of a merged facet keeps its plane up to
        // rounding)
        struct Acc
        {
            Eigen::Vector3d normalArea{Eigen::Vector3d::Zero()}, centroidArea{Eigen::Vector3d::Zero()};
            double area{0.0};
            std::vector<int> corners;
        };
        std::vector<Acc> acc;
        std::vector<Eigen::Vector4d> planes;  // of the first triangle of each face
        triangleFace_.assign(triangles_.size(), -1);
        double volume6 = 0.0, totalArea = 0.0;
        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
        for (const Eigen::Vector3d &v : hullVertices_)
            mean += v;
        mean /= static_cast<double>(hullVertices_.size());
        Eigen::Vector3d moment = Eigen::Vector3d::Zero();
        for (std::size_t i = 0; i < triangles_.size(); ++i)
        {
            const Eigen::Vector3d &a = hullVertices_[triangles_[i][0]], &b = hullVertices_[triangles_[i][1]],
                                  &c = hullVertices_[triangles_[i][2]];
            const Eigen::Vector3d cross = (b - a).cross(c - a);
            const double area = 0.5 * cross.norm();
            const Eigen::Vector3d n = area > 0.0 ? Eigen::Vector3d(cross / (2.0 * area)) : Eigen::Vector3d::UnitZ();
            const double offset = -n.dot(a);
            int face = -1;
            for (std::size_t f = 0; f < planes.size(); ++f)
                if (planes[f].head<3>().dot(n) > 1.0 - 1e-9 && std::abs(planes[f][3] - offset) <= 1e-8 * size)
                {
                    face = static_cast<int>(f);
                    break;
                }
            if (face < 0)
            {
                face = static_cast<int>(planes.size());
                planes.emplace_back(n.x(), n.y(), n.z(), offset);
                acc.emplace_back();
            }
            triangleFace_[i] = face;
            Acc &f = acc[static_cast<std::size_t>(face)];
            f.normalArea += area * n;
            f.centroidArea += area * (a + b + c) / 3.0;
            f.area += area;
            for (int k = 0; k < 3; ++k)
                f.corners.push_back(triangles_[i][k]);
            totalArea += area;
            cumulativeArea_.push_back(totalArea);
            const double v6 = (a - mean).dot((b - mean).cross(c - mean));
            volume6 += v6;
            moment += v6 * (mean + a + b + c) / 4.0;
            for (int k = 0; k < 3; ++k)
            {
                const int u = triangles_[i][k], w = triangles_[i][(k + 1) % 3];
                edges_.emplace_back(std::min(u, w), std::max(u, w));
            }
        }
        std::sort(edges_.begin(), edges_.end());
        edges_.erase(std::unique(edges_.begin(), edges_.end()), edges_.end());

        for (Acc &a : acc)
        {
            Face face;
            face.area = a.area;
            face.normal = a.normalArea.norm() > 0.0 ? Eigen::Vector3d(a.normalArea.normalized())
                                                    : Eigen::Vector3d(planes[&a - acc.data()].head<3>());
            face.centroid = a.area > 0.0 ? Eigen::Vector3d(a.centroidArea / a.area)
                                         : hullVertices_[static_cast<std::size_t>(a.corners.front())];
            face.offset = -face.normal.dot(face.centroid);
            // the corners in angular order about the centroid (the face is convex)
            std::sort(a.corners.begin(), a.corners.end());
            a.corners.erase(std::unique(a.corners.begin(), a.corners.end()), a.corners.end());
            const Eigen::Vector3d u = (std::abs(face.normal.x()) < 0.9 ? Eigen::Vector3d::UnitX()
                                                                        : Eigen::Vector3d::UnitY())
                                          .cross(face.normal)
                                          .normalized();
            const Eigen::Vector3d w = face.normal.cross(u);
            std::vector<std::pair<double, int>> byAngle;
            for (int k : a.corners)
            {
                const Eigen::Vector3d d = hullVertices_[static_cast<std::size_t>(k)] - face.centroid;
                byAngle.emplace_back(std::atan2(d.dot(w), d.dot(u)), k);
            }
            std::sort(byAngle.begin(), byAngle.end());
            for (const auto &e : byAngle)
                face.polygon.push_back(hullVertices_[static_cast<std::size_t>(e.second)]);
            faces_.push_back(std::move(face));
        }
        // largest first (ties: the order found), the triangles' face indices follow
        std::vector<int> order(faces_.size());
        for (std::size_t i = 0; i < order.size(); ++i)
            order[i] = static_cast<int>(i);
        std::stable_sort(order.begin(), order.end(),
                         [&](int a, int b) { return faces_[static_cast<std::size_t>(a)].area >
                                                    faces_[static_cast<std::size_t>(b)].area; });
        std::vector<int> rank(order.size());
        std::vector<Face> sorted;
        for (std::size_t i = 0; i < order.size(); ++i)
        {
            rank[static_cast<std::size_t>(order[i])] = static_cast<int>(i);
            sorted.push_back(std::move(faces_[static_cast<std::size_t>(order[i])]));
        }
        faces_ = std::move(sorted);
        for (int &f : triangleFace_)
            f = rank[static_cast<std::size_t>(f)];

        const double volume = volume6 / 6.0;
        if (!(volume > 0.0))
            throwError("ConvexPolyhedronPrimitive: the hull has no volume");
        const Eigen::Vector3d com = moment / volume6;
        double reach = 0.0;
        for (const Eigen::Vector3d &v : hullVertices_)
            reach = std::max(reach, (v - com).norm());
        setProperties(com, reach, volume, totalArea);
    }

    double ConvexPolyhedronPrimitive::support(const Eigen::Vector3d &n) const
    {
        double best = -kInf;
        for (const Eigen::Vector3d &v : hullVertices_)
            best = std::max(best, n.dot(v));
        return best;
    }

    bool ConvexPolyhedronPrimitive::rayEntry(const Eigen::Vector3d &o, const Eigen::Vector3d &u, double &t,
                                             Eigen::Vector3d *normal_O) const
    {
        double enter = -kInf, leave = kInf;
        int entered = -1;
        for (std::size_t f = 0; f < faces_.size(); ++f)
        {
            const double value = faces_[f].normal.dot(o) + faces_[f].offset, rate = faces_[f].normal.dot(u);
            if (rate == 0.0)
            {
                if (value > 0.0)
                    return false;
                continue;
            }
            const double s = -value / rate;
            if (rate < 0.0)
            {
                if (s > enter)
                    enter = s, entered = static_cast<int>(f);
            }
            else
                leave = std::min(leave, s);
        }
        if (entered < 0 || enter > leave || enter < 0.0)
            return false;
        t = enter;
        if (normal_O)
            *normal_O = faces_[static_cast<std::size_t>(entered)].normal;
        return true;
    }

    double ConvexPolyhedronPrimitive::distanceLowerBound(const Eigen::Vector3d &p_O) const
    {
        double best = -kInf;
        for (const Face &f : faces_)
            best = std::max(best, f.normal.dot(p_O) + f.offset);
        return best;
    }

    double ConvexPolyhedronPrimitive::signedDistance(const Eigen::Vector3d &p_O) const
    {
        const double inside = distanceLowerBound(p_O);
        if (inside <= 0.0)
            return inside;
        double best = kInf;
        for (std::size_t i = 0; i < triangles_.size(); ++i)
        {
            const Face &f = faces_[static_cast<std::size_t>(triangleFace_[i])];
            const double plane = f.normal.dot(p_O) + f.offset;
            if (plane <= 0.0 || plane >= best)
                continue;  // the nearest point is on a triangle facing p, no nearer than its plane
            const Eigen::Vector3d q = closestOnTriangle(p_O, hullVertices_[triangles_[i][0]],
                                                        hullVertices_[triangles_[i][1]], hullVertices_[triangles_[i][2]]);
            best = std::min(best, (p_O - q).norm());
        }
        return best;
    }

    Eigen::Vector3d ConvexPolyhedronPrimitive::surfaceNormal(const Eigen::Vector3d &q, int nearestFace) const
    {
        const double tol = 1e3 * surfaceTolerance();
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (const Face &f : faces_)
            if (std::abs(f.normal.dot(q) + f.offset) <= tol)
                sum += f.normal;
        if (sum.norm() < 1e-12)
            return faces_[static_cast<std::size_t>(nearestFace)].normal;
        return sum.normalized();
    }

    Eigen::Vector3d ConvexPolyhedronPrimitive::closestSurfacePoint(const Eigen::Vector3d &p_O,
                                                                   Eigen::Vector3d *normal_O) const
    {
        int nearest = 0;
        double inside = -kInf;
        for (std::size_t f = 0; f < faces_.size(); ++f)
        {
            const double v = faces_[f].normal.dot(p_O) + faces_[f].offset;
            if (v > inside)
                inside = v, nearest = static_cast<int>(f);
        }
        if (inside <= 0.0)
        {
            // inside: the projection onto the nearest face plane lies on that face
            const Eigen::Vector3d q = p_O - inside * faces_[static_cast<std::size_t>(nearest)].normal;
            if (normal_O)
                *normal_O = surfaceNormal(q, nearest);
            return q;
        }
        double best = kInf;
        Eigen::Vector3d q = p_O;
        for (std::size_t i = 0; i < triangles_.size(); ++i)
        {
            const Face &f = faces_[static_cast<std::size_t>(triangleFace_[i])];
            const double plane = f.normal.dot(p_O) + f.offset;
            if (plane <= 0.0 || plane >= best)
                continue;
            const Eigen::Vector3d c = closestOnTriangle(p_O, hullVertices_[triangles_[i][0]],
                                                        hullVertices_[triangles_[i][1]], hullVertices_[triangles_[i][2]]);
            const double d = (p_O - c).norm();
            if (d < best)
                best = d, q = c, nearest = triangleFace_[i];
        }
        if (normal_O)
        {
            if (best > surfaceTolerance())
                *normal_O = (p_O - q) / best;
            else
                *normal_O = surfaceNormal(q, nearest);
        }
        return q;
    }

    Eigen::Vector3d ConvexPolyhedronPrimitive::sampleSurface(ompl::RNG &rng, Eigen::Vector3d *normal_O) const
    {
        const double pick = rng.uniform01() * cumulativeArea_.back();
        std::size_t i = static_cast<std::size_t>(
            std::upper_bound(cumulativeArea_.begin(), cumulativeArea_.end(), pick) - cumulativeArea_.begin());
        i = std::min(i, triangles_.size() - 1);
        const double r1 = std::sqrt(rng.uniform01()), r2 = rng.uniform01();
        const Eigen::Vector3d &a = hullVertices_[triangles_[i][0]], &b = hullVertices_[triangles_[i][1]],
                              &c = hullVertices_[triangles_[i][2]];
        if (normal_O)
            *normal_O = faces_[static_cast<std::size_t>(triangleFace_[i])].normal;
        return (1.0 - r1) * a + r1 * (1.0 - r2) * b + r1 * r2 * c;
    }

    std::string ConvexPolyhedronPrimitive::describe() const
    {
        Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf), hi = -lo;
        for (const Eigen::Vector3d &v : hullVertices_)
        {
            lo = lo.cwiseMin(v);
            hi = hi.cwiseMax(v);
        }
        std::ostringstream os;
        os << std::setprecision(3) << "convex_polyhedron of " << hullVertices_.size() << " vertices, " << faces_.size()
           << " faces, " << hi.x() - lo.x() << " x " << hi.y() - lo.y() << " x " << hi.z() - lo.z();
        return os.str();
    }
}  // namespace ompl_grasp
