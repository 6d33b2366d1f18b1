/* ompl_grasp tests: vertex sets of convex polyhedra (centred on their bounding box, z up), shared by the tests. */
#ifndef OMPL_GRASP_TESTS_POLYHEDRA_H
#define OMPL_GRASP_TESTS_POLYHEDRA_H

#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <ompl/util/RandomNumbers.h>

namespace ompl_grasp_test
{
    /** The 8 corners of an x by y by z box. */
    inline std::vector<Eigen::Vector3d> boxCorners(double x, double y, double z)
    {
        std::vector<Eigen::Vector3d> v;
        for (double sx : {-0.5, 0.5})
            for (double sy : {-0.5, 0.5})
                for (double sz : {-0.5, 0.5})
                    v.emplace_back(sx * x, sy * y, sz * z);
        return v;
    }

    /** A right prism over a regular n-gon of circumradius r (a corner on +x), height h along z. */
    inline std::vector<Eigen::Vector3d> prismVertices(int n, double r, double h)
    {
        std::vector<Eigen::Vector3d> v;
        for (double z : {-0.5 * h, 0.5 * h})
            for (int k = 0; k < n; ++k)
            {
                const double a = 2.0 * 3.14159265358979323846 * k / n;
                v.emplace_back(r * std::cos(a), r * std::sin(a), z);
            }
        return v;
    }

    /** A right triangular prism: a w (x) by d (y) base, its vertical face at y = -d/2 of height h, the slope
        facing +y. */
    inline std::vector<Eigen::Vector3d> wedgeVertices(double w, double d, double h)
    {
        std::vector<Eigen::Vector3d> v;
        for (double sx : {-0.5, 0.5})
        {
            v.emplace_back(sx * w, -0.5 * d, -0.5 * h);
            v.emplace_back(sx * w, 0.5 * d, -0.5 * h);
            v.emplace_back(sx * w, -0.5 * d, 0.5 * h);
        }
        return v;
    }

    /** A square frustum: base side b at z = -h/2, top side t at z = +h/2. */
    inline std::vector<Eigen::Vector3d> frustumVertices(double b, double t, double h)
    {
        std::vector<Eigen::Vector3d> v;
        for (double sx : {-0.5, 0.5})
            for (double sy : {-0.5, 0.5})
            {
                v.emplace_back(sx * b, sy * b, -0.5 * h);
                v.emplace_back(sx * t, sy * t, 0.5 * h);
            }
        return v;
    }

    /** \a n points uniform in a ball of radius r (ompl::RNG seeded with \a seed): most are inside their hull. */
    inline std::vector<Eigen::Vector3d> randomHullPoints(int n, double r, unsigned seed)
    {
        ompl::RNG rng(seed);
        std::vector<Eigen::Vector3d> v;
        while (static_cast<int>(v.size()) < n)
        {
            const Eigen::Vector3d p(rng.uniformReal(-r, r), rng.uniformReal(-r, r), rng.uniformReal(-r, r));
            if (p.norm() <= r)
                v.push_back(p);
        }
        return v;
    }
}  // namespace ompl_grasp_test

#endif
