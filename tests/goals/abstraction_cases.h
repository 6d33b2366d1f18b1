/* Generated test objects for the object abstraction (tests and bench/bench_abstraction): noisy primitives in random
   poses, complete or partial, a mug, a convex blob and a finely tessellated cylinder mesh. */
#ifndef OMPL_GRASP_TESTS_GOALS_ABSTRACTION_CASES_H
#define OMPL_GRASP_TESTS_GOALS_ABSTRACTION_CASES_H

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/goals/Primitive.h"
#include "ompl_grasp/validity/Mesh.h"
#include "ompl_grasp/validity/Shape.h"

namespace ompl_grasp_test
{
    constexpr double kAbstractionPi = 3.14159265358979323846;

    /** A generated object: the true primitive and its pose X_OP, and the noisy points in O. */
    struct AbstractionCase
    {
        ompl_grasp::ShapeSpec truth;
        Eigen::Isometry3d X_OP{Eigen::Isometry3d::Identity()};
        ompl_grasp::PointCloud cloud;
    };

    /** Random generic dimensions (m) of a category: sizes 4-16 cm, ratios away from the degenerate cases
        (no equal ellipsoid axes, truncated cones with rt / rb in [0.3, 0.7]). */
    inline ompl_grasp::ShapeSpec randomSpec(ompl_grasp::ShapeType type, ompl::RNG &rng)
    {
        using ompl_grasp::ShapeType;
        ompl_grasp::ShapeSpec s;
        s.type = type;
        switch (type)
        {
            case ShapeType::Sphere:
                s.dimensions = {rng.uniformReal(0.02, 0.08)};
                break;
            case ShapeType::Ellipsoid:
            {
                const double a = rng.uniformReal(0.04, 0.08);
                const double b = a * rng.uniformReal(0.5, 0.8);
                const double c = b * rng.uniformReal(0.5, 0.8);
                s.dimensions = {a, b, c};
                break;
            }
            case ShapeType::Box:
            {
                const double x = rng.uniformReal(0.05, 0.16);
                s.dimensions = {x, x * rng.uniformReal(0.3, 1.0), x * rng.uniformReal(0.3, 1.0)};
                break;
            }
            case ShapeType::Cylinder:
            {
                const double r = rng.uniformReal(0.02, 0.06);
                s.dimensions = {r * rng.uniformReal(0.6, 5.0), r};
                break;
            }
            case ShapeType::Capsule:
            {
                const double r = rng.uniformReal(0.02, 0.05);
                s.dimensions = {r * rng.uniformReal(1.0, 4.0), r};
                break;
            }
            case ShapeType::Cone:
            {
                const double r = rng.uniformReal(0.02, 0.06);
                s.dimensions = {r * rng.uniformReal(1.2, 4.0), r};
                break;
            }
            case ShapeType::TruncatedCone:
            {
                const double rb = rng.uniformReal(0.02, 0.06);
                s.dimensions = {rb * rng.uniformReal(1.0, 4.0), rb, rb * rng.uniformReal(0.3, 0.7)};
                break;
            }
            case ShapeType::ConvexPolyhedron:  // not a fitted category
                break;
        }
        return s;
    }

    inline Eigen::Isometry3d randomPose(ompl::RNG &rng)
    {
        double q[4];
        rng.quaternion(q);  // x, y, z, w
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
        X.linear() = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
        X.translation() = Eigen::Vector3d(rng.uniformReal(-0.5, 0.5), rng.uniformReal(-0.5, 0.5),
                                          rng.uniformReal(0.0, 1.0));
        return X;
    }

    /** Drop the fraction \a fraction of the points farthest along a random direction (a partial view). */
    inline void dropSide(std::vector<Eigen::Vector3d> &points, double fraction, ompl::RNG &rng)
    {
        const Eigen::Vector3d u = ompl_grasp::sampleUnitVector(rng);
        std::vector<double> key(points.size());
        for (std::size_t i = 0; i < points.size(); ++i)
            key[i] = points[i].dot(u);
        std::vector<double> sorted = key;
        const std::size_t keep = static_cast<std::size_t>((1.0 - fraction) * points.size());
        std::nth_element(sorted.begin(), sorted.begin() + keep, sorted.end());
        const double cut = sorted[keep];
        std::vector<Eigen::Vector3d> out;
        for (std::size_t i = 0; i < points.size(); ++i)
            if (key[i] < cut)
                out.push_back(points[i]);
        points.swap(out);
    }

    /** \a count surface points of \a spec with Gaussian noise of \a noise times its largest extent, in a random
        pose; with \a partial, 10-30 % of the surface (one side of a random plane) is missing. */
    inline AbstractionCase noisyPrimitive(ompl_grasp::ShapeType type, bool partial, ompl::RNG &rng,
                                          std::size_t count = 2000, double noise = 0.01)
    {
        AbstractionCase c;
        c.truth = randomSpec(type, rng);
        c.X_OP = randomPose(rng);
        const ompl_grasp::PrimitivePtr prim = ompl_grasp::Primitive::create(c.truth);
        const double sigma = noise * 2.0 * ompl_grasp::shapeHalfExtents(c.truth).maxCoeff();
        std::vector<Eigen::Vector3d> pts;
        pts.reserve(count);
        for (std::size_t i = 0; i < count; ++i)
        {
            const Eigen::Vector3d p = prim->sampleSurface(rng);
            const Eigen::Vector3d e(rng.gaussian01(), rng.gaussian01(), rng.gaussian01());
            pts.push_back(c.X_OP * (p + sigma * e));
        }
        if (partial)
            dropSide(pts, rng.uniformReal(0.1, 0.3), rng);
        c.cloud.points = std::move(pts);
        return c;
    }

    /** Largest relative error of the fitted dimensions against the true ones, with the conventions that are not
        unique: box and ellipsoid axes compared sorted, a truncated cone's two radii compared as a sorted pair. */
    inline double dimensionError(const ompl_grasp::ShapeSpec &truth, const ompl_grasp::ShapeSpec &fit)
    {
        using ompl_grasp::ShapeType;
        std::vector<double> a = truth.dimensions, b = fit.dimensions;
        if (a.size() != b.size())
            return 1e9;
        if (truth.type == ShapeType::Box || truth.type == ShapeType::Ellipsoid)
        {
            std::sort(a.begin(), a.end());
            std::sort(b.begin(), b.end());
        }
        if (truth.type == ShapeType::TruncatedCone)
        {
            std::sort(a.begin() + 1, a.end());
            std::sort(b.begin() + 1, b.end());
        }
        double worst = 0.0;
        for (std::size_t i = 0; i < a.size(); ++i)
            worst = std::max(worst, std::abs(b[i] - a[i]) / a[i]);
        return worst;
    }

    /** A mug as a point cloud: a closed cylinder (radius 4 cm, height 10 cm, axis z) and a handle, a half torus
        (major radius 3 cm, tube radius 7 mm) in the x-z plane on its +x side; 1 mm noise. */
    inline ompl_grasp::PointCloud mugCloud(ompl::RNG &rng, std::size_t count = 3000)
    {
        const double R = 0.04, H = 0.10, major = 0.03, tube = 0.007;
        ompl_grasp::ShapeSpec body;
        body.type = ompl_grasp::ShapeType::Cylinder;
        body.dimensions = {H, R};
        const ompl_grasp::PrimitivePtr cyl = ompl_grasp::Primitive::create(body);
        const double bodyArea = cyl->surfaceArea();
        const double handleArea = 0.5 * 4.0 * kAbstractionPi * kAbstractionPi * major * tube;
        ompl_grasp::PointCloud cloud;
        while (cloud.points.size() < count)
        {
            Eigen::Vector3d p;
            if (rng.uniform01() < bodyArea / (bodyArea + handleArea))
            {
                p = cyl->sampleSurface(rng);
                // hide the body surface inside the handle's tube
                const Eigen::Vector2d xz(p.x() - R, p.z());
                const double ring = std::abs(xz.norm() - major);
                if (std::hypot(ring, p.y()) < tube && p.x() > 0)
                    continue;
            }
            else
            {
                // torus point (u around the ring, v around the tube), area-uniform by rejection on (major + tube cos v)
                const double u = rng.uniformReal(-0.5 * kAbstractionPi, 0.5 * kAbstractionPi);
                const double v = rng.uniformReal(-kAbstractionPi, kAbstractionPi);
                if (rng.uniform01() * (major + tube) > major + tube * std::cos(v))
                    continue;
                const double rr = major + tube * std::cos(v);
                p = Eigen::Vector3d(R + rr * std::cos(u), tube * std::sin(v), rr * std::sin(u));
                if (std::hypot(p.x(), p.y()) < R)
                    continue;  // inside the body
            }
            const Eigen::Vector3d e(rng.gaussian01(), rng.gaussian01(), rng.gaussian01());
            cloud.points.push_back(p + 0.001 * e);
        }
        return cloud;
    }

    /** A random convex polyhedron of \a planes random faces at 3-6 cm from its centre, as surface points (rays
        from the centre; not area-uniform), no noise. */
    inline ompl_grasp::PointCloud convexBlob(ompl::RNG &rng, std::size_t count = 2000, int planes = 7)
    {
        for (;;)
        {
            std::vector<Eigen::Vector4d> faces;
            for (int i = 0; i < planes; ++i)
            {
                const Eigen::Vector3d n = ompl_grasp::sampleUnitVector(rng);
                faces.emplace_back(n.x(), n.y(), n.z(), rng.uniformReal(0.03, 0.06));
            }
            ompl_grasp::PointCloud cloud;
            bool bounded = true;
            for (std::size_t i = 0; i < count && bounded; ++i)
            {
                const Eigen::Vector3d d = ompl_grasp::sampleUnitVector(rng);
                double t = 1e9;
                for (const auto &f : faces)
                {
                    const double nd = f.head<3>().dot(d);
                    if (nd > 1e-9)
                        t = std::min(t, f[3] / nd);
                }
                if (t > 1.0)
                    bounded = false;
                cloud.points.push_back(t * d);
            }
            if (bounded)
                return cloud;
        }
    }

    /** A closed cylinder mesh (height \a h, radius \a r, axis z, centred) with \a segments around and \a rings
        along the side: 2 segments (rings + 1) triangles. */
    inline ompl_grasp::TriangleMesh cylinderMesh(double h, double r, int segments, int rings)
    {
        ompl_grasp::TriangleMesh mesh;
        for (int k = 0; k <= rings; ++k)
            for (int i = 0; i < segments; ++i)
            {
                const double a = 2.0 * kAbstractionPi * i / segments;
                mesh.vertices.emplace_back(r * std::cos(a), r * std::sin(a), -0.5 * h + h * k / rings);
            }
        const int bottom = static_cast<int>(mesh.vertices.size());
        mesh.vertices.emplace_back(0.0, 0.0, -0.5 * h);
        mesh.vertices.emplace_back(0.0, 0.0, 0.5 * h);
        for (int k = 0; k < rings; ++k)
            for (int i = 0; i < segments; ++i)
            {
                const int j = (i + 1) % segments;
                const int a = k * segments + i, b = k * segments + j, c = (k + 1) * segments + i,
                          d = (k + 1) * segments + j;
                mesh.triangles.emplace_back(a, b, d);
                mesh.triangles.emplace_back(a, d, c);
            }
        for (int i = 0; i < segments; ++i)
        {
            const int j = (i + 1) % segments;
            mesh.triangles.emplace_back(bottom, j, i);
            mesh.triangles.emplace_back(bottom + 1, rings * segments + i, rings * segments + j);
        }
        return mesh;
    }
    /** A mug mesh as two overlapping pieces in one triangle list (as convex decompositions are shipped): the body,
        cylinderMesh(0.10, 0.04, segments, rings), and the handle, a half torus (major radius 3 cm, tube radius 7
        mm) in the x-z plane centred on the body's +x side, \a handleU x \a handleV quads. */
    inline ompl_grasp::TriangleMesh mugMesh(int segments, int rings, int handleU, int handleV)
    {
        ompl_grasp::TriangleMesh mesh = cylinderMesh(0.10, 0.04, segments, rings);
        const double R = 0.04, major = 0.03, tube = 0.007;
        const int base = static_cast<int>(mesh.vertices.size());
        for (int i = 0; i <= handleU; ++i)
        {
            const double u = -0.5 * kAbstractionPi + kAbstractionPi * i / handleU;
            for (int j = 0; j < handleV; ++j)
            {
                const double v = 2.0 * kAbstractionPi * j / handleV;
                const double rr = major + tube * std::cos(v);
                mesh.vertices.emplace_back(R + rr * std::cos(u), tube * std::sin(v), rr * std::sin(u));
            }
        }
        for (int i = 0; i < handleU; ++i)
            for (int j = 0; j < handleV; ++j)
            {
                const int jn = (j + 1) % handleV;
                const int a = base + i * handleV + j, b = base + i * handleV + jn, c = base + (i + 1) * handleV + j,
                          d = base + (i + 1) * handleV + jn;
                mesh.triangles.emplace_back(a, b, d);
                mesh.triangles.emplace_back(a, d, c);
            }
        return mesh;
    }
}  // namespace ompl_grasp_test

#endif
