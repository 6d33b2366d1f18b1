#include "ompl_grasp/goals/Primitive.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <sstream>
#include <utility>

#include "ompl_grasp/Error.h"

namespace ompl_grasp
{
    namespace
    {
        constexpr double kPi = 3.14159265358979323846;
        constexpr double kTwoPi = 2.0 * kPi;

        ShapeSpec makeSpec(ShapeType type, std::initializer_list<double> dimensions)
        {
            ShapeSpec spec;
            spec.type = type;
            spec.dimensions.assign(dimensions.begin(), dimensions.end());
            return spec;
        }

        /* ---- Ellipsoid closest point (Eberly's reduction; safeguarded root finding on the Lagrange parameter).
           e: semi-axes sorted decreasingly, y: query in the first octant (y >= 0), x: result (x >= 0).
           With m = e[last] and sigma = 1 + t / m^2 (t the Lagrange parameter) the closest point is
           x_i = r_i y_i / (sigma + d_i), r_i = e_i^2 / m^2, d_i = r_i - 1, where sigma > 0 is the unique root of
           F(sigma) = sum_i (r_i z_i / (sigma + d_i))^2 - 1, z_i = y_i / e_i (Eberly 2013). Using sigma (instead
           of t or s = sigma - 1) keeps full relative precision when the root is close to 0 (interior points near
           the plane of the two largest axes). F is decreasing and convex on sigma > 0 and the root lies in
           [z_last, hi]. The bracket is first shrunk by geometric means while it spans more than a factor 2, then
           Newton's method runs from the lower end: on a convex decreasing function it increases monotonically
           toward the root without overshooting, and converges quadratically; it stops when F <= 0 or the step
           falls below the resolution of sigma (result accurate to a few ulp). */
        constexpr int kMaxRootIterations = 200;

        double ellipsoidRoot(int n, const double *rz, const double *d, double zLast, double g)
        {
            double lo = zLast;
            double hi = 1.0;
            if (g > 0.0)
            {
                double s = 0.0;
                for (int i = 0; i < n; ++i)
                    s = std::hypot(s, rz[i]);
                hi = s;
            }
            auto evaluate = [&](double sigma, double *derivative)
            {
                double f = -1.0, df = 0.0;
                for (int i = 0; i < n; ++i)
                {
                    const double inv = 1.0 / (sigma + d[i]);
                    const double ratio = rz[i] * inv;
                    f += ratio * ratio;
                    df -= 2.0 * ratio * ratio * inv;
                }
                if (derivative)
                    *derivative = df;
                return f;
            };
            int it = 0;
            for (; it < kMaxRootIterations && hi > 2.0 * lo; ++it)
            {
                const double sigma = std::sqrt(lo) * std::sqrt(hi);
                const double f = evaluate(sigma, nullptr);
                if (f > 0.0)
                    lo = sigma;
                else if (f < 0.0)
                    hi = sigma;
                else
                    return sigma;
            }
            double sigma = lo;
            for (; it < kMaxRootIterations; ++it)
            {
                double df;
                const double f = evaluate(sigma, &df);
                if (!(f > 0.0) || !(df < 0.0))
                    break;
                double next = sigma - f / df;
                if (!(next < hi))
                    next = 0.5 * (sigma + hi);  // safeguard against rounding; not reached in exact arithmetic
                if (!(next > sigma))
                    break;
                sigma = next;
            }
            return sigma;
        }

        /* General position (all y_i > 0) for n = 2 or 3 sorted axes. */
        void ellipsoidGeneral(int n, const double *e, const double *y, double *x)
        {
            const double m = e[n - 1];
            double rz[3], d[3], r[3];
            double g = -1.0;
            for (int i = 0; i < n; ++i)
            {
                const double z = y[i] / e[i];
                g += z * z;
                r[i] = (e[i] / m) * (e[i] / m);
                d[i] = (e[i] - m) * (e[i] + m) / (m * m);
                rz[i] = r[i] * z;
            }
            if (g == 0.0)
            {
                for (int i = 0; i < n; ++i)
                    x[i] = y[i];
                return;
            }
            const double sigma = ellipsoidRoot(n, rz, d, y[n - 1] / m, g);
            for (int i = 0; i < n; ++i)
                x[i] = r[i] * y[i] / (sigma + d[i]);
        }

        void ellipseClosest(double e0, double e1, double y0, double y1, double &x0, double &x1)
        {
            if (y1 > 0.0)
            {
                if (y0 > 0.0)
                {
                    const double e[2] = {e0, e1}, y[2] = {y0, y1};
                    double x[2];
                    ellipsoidGeneral(2, e, y, x);
                    x0 = x[0];
                    x1 = x[1];
                }
                else
                {
                    x0 = 0.0;
                    x1 = e1;
                }
            }
            else
            {
                const double numer0 = e0 * y0;
                const double denom0 = (e0 - e1) * (e0 + e1);
                if (numer0 < denom0)
                {
                    const double xde0 = numer0 / denom0;
                    x0 = e0 * xde0;
                    x1 = e1 * std::sqrt(std::max(0.0, 1.0 - xde0 * xde0));
                }
                else
                {
                    x0 = e0;
                    x1 = 0.0;
                }
            }
        }

        void ellipsoidClosest(const double *e, const double *y, double *x)
        {
            if (y[2] > 0.0)
            {
                if (y[1] > 0.0)
                {
                    if (y[0] > 0.0)
                        ellipsoidGeneral(3, e, y, x);
                    else
                    {
                        x[0] = 0.0;
                        ellipseClosest(e[1], e[2], y[1], y[2], x[1], x[2]);
                    }
                }
                else
                {
                    x[1] = 0.0;
                    if (y[0] > 0.0)
                        ellipseClosest(e[0], e[2], y[0], y[2], x[0], x[2]);
                    else
                    {
                        x[0] = 0.0;
                        x[2] = e[2];
                    }
                }
                return;
            }
            // y[2] == 0: an interior point near the centre may have its closest point off the plane.
            const double denom0 = (e[0] - e[2]) * (e[0] + e[2]);
            const double denom1 = (e[1] - e[2]) * (e[1] + e[2]);
            const double numer0 = e[0] * y[0];
            const double numer1 = e[1] * y[1];
            if (numer0 < denom0 && numer1 < denom1)
            {
                const double xde0 = numer0 / denom0;
                const double xde1 = numer1 / denom1;
                const double discr = 1.0 - xde0 * xde0 - xde1 * xde1;
                if (discr > 0.0)
                {
                    x[0] = e[0] * xde0;
                    x[1] = e[1] * xde1;
                    x[2] = e[2] * std::sqrt(discr);
                    return;
                }
            }
            x[2] = 0.0;
            ellipseClosest(e[0], e[1], y[0], y[1], x[0], x[1]);
        }

        template <typename... T>
        std::string describeShape(const char *name, T... fields)
        {
            std::ostringstream os;
            os << name;
            ((os << ' ' << fields.first << '=' << fields.second), ...);
            return os.str();
        }

        std::pair<const char *, double> field(const char *name, double value)
        {
            return {name, value};
        }
    }  // namespace

    // ------------------------------------------------------------------------------------------------ Primitive

    Eigen::Vector3d sampleUnitVector(ompl::RNG &rng)
    {
        // Archimedes: the z coordinate of a uniform point on the unit sphere is uniform in [-1, 1]
        const double z = rng.uniformReal(-1.0, 1.0);
        const double phi = rng.uniformReal(0.0, kTwoPi);
        const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
        return {s * std::cos(phi), s * std::sin(phi), z};
    }

    Primitive::Primitive(ShapeSpec spec, const std::string &context) : spec_(std::move(spec))
    {
        spec_.validate(context);
        geometry_ = createCollisionGeometry(spec_);
        boundingRadius_ = ompl_grasp::boundingRadius(spec_);
        surfaceTolerance_ = 1e-10 * boundingRadius_;
    }

    void Primitive::setProperties(const Eigen::Vector3d &com, double characteristicLength, double volume,
                                  double surfaceArea)
    {
        com_ = com;
        characteristicLength_ = characteristicLength;
        volume_ = volume;
        surfaceArea_ = surfaceArea;
    }

    PrimitivePtr Primitive::create(const ShapeSpec &spec)
    {
        spec.validate("Primitive::create");
        const auto &d = spec.dimensions;
        switch (spec.type)
        {
            case ShapeType::Sphere:
                return std::make_shared<SpherePrimitive>(d[0]);
            case ShapeType::Ellipsoid:
                return std::make_shared<EllipsoidPrimitive>(d[0], d[1], d[2]);
            case ShapeType::Box:
                return std::make_shared<BoxPrimitive>(d[0], d[1], d[2]);
            case ShapeType::Capsule:
                return std::make_shared<CapsulePrimitive>(d[0], d[1]);
            case ShapeType::Cylinder:
                return std::make_shared<CylinderPrimitive>(d[0], d[1]);
            case ShapeType::Cone:
                return std::make_shared<ConePrimitive>(d[0], d[1]);
            case ShapeType::TruncatedCone:
                return std::make_shared<TruncatedConePrimitive>(d[0], d[1], d[2]);
            case ShapeType::ConvexPolyhedron:
                return std::make_shared<ConvexPolyhedronPrimitive>(spec.vertices);
        }
        throwError("Primitive::create: unknown shape type ", static_cast<int>(spec.type));
    }

    Eigen::Vector3d Primitive::outwardNormal(const Eigen::Vector3d &pSurface_O) const
    {
        Eigen::Vector3d normal;
        closestSurfacePoint(pSurface_O, &normal);
        return normal;
    }

    // ------------------------------------------------------------------------------------------------ Sphere

    SpherePrimitive::SpherePrimitive(double radius)
      : Primitive(makeSpec(ShapeType::Sphere, {radius}), "SpherePrimitive"), radius_(radius)
    {
        setProperties(Eigen::Vector3d::Zero(), radius_, 4.0 / 3.0 * kPi * radius_ * radius_ * radius_,
                      4.0 * kPi * radius_ * radius_);
    }

    double SpherePrimitive::signedDistance(const Eigen::Vector3d &p_O) const
    {
        return p_O.norm() - radius_;
    }

    Eigen::Vector3d SpherePrimitive::closestSurfacePoint(const Eigen::Vector3d &p_O, Eigen::Vector3d *normal_O) const
    {
        const double n = p_O.norm();
        const Eigen::Vector3d dir = n > 0.0 ? Eigen::Vector3d(p_O / n) : Eigen::Vector3d::UnitZ();
        if (normal_O)
            *normal_O = dir;
        return radius_ * dir;
    }

    Eigen::Vector3d SpherePrimitive::sampleSurface(ompl::RNG &rng, Eigen::Vector3d *normal_O) const
    {
        const Eigen::Vector3d dir = sampleUnitVector(rng);
        if (normal_O)
            *normal_O = dir;
        return radius_ * dir;
    }

    std::string SpherePrimitive::describe() const
    {
        return describeShape("sphere", field("r", radius_));
    }

    // ------------------------------------------------------------------------------------------------ Ellipsoid

    EllipsoidPrimitive::EllipsoidPrimitive(double a, double b, double c)
      : Primitive(makeSpec(ShapeType::Ellipsoid, {a, b, c}), "EllipsoidPrimitive"), semiAxes_(a, b, c)
    {
        order_[0] = 0;
        order_[1] = 1;
        order_[2] = 2;
        std::stable_sort(order_, order_ + 3, [this](int i, int j) { return semiAxes_[i] > semiAxes_[j]; });
        for (int i = 0; i < 3; ++i)
            sorted_[i] = semiAxes_[order_[i]];
        const double A = sorted_[0], B = sorted_[1], C = sorted_[2];
        maxAreaElement_ = A * B;

        // Legendre: S = 2 pi C^2 + 2 pi A B / sin(phi) (E(phi, k) sin^2(phi) + F(phi, k) cos^2(phi)),
        // cos(phi) = C / A, k^2 = A^2 (B^2 - C^2) / (B^2 (A^2 - C^2)), for A >= B >= C.
        double area = 4.0 * kPi * A * A;
        if (A > C)
        {
            const double sinPhi = std::sqrt((A - C) * (A + C)) / A;
            const double phi = std::atan2(std::sqrt((A - C) * (A + C)), C);
            const double k2 = (A * A * (B - C) * (B + C)) / (B * B * (A - C) * (A + C));
            const double k = std::sqrt(std::min(1.0, std::max(0.0, k2)));
            const double cosPhi = C / A;
            area = 2.0 * kPi * C * C +
                   2.0 * kPi * A * B / sinPhi *
                       (std::ellint_2(k, phi) * sinPhi * sinPhi + std::ellint_1(k, phi) * cosPhi * cosPhi);
        }
        setProperties(Eigen::Vector3d::Zero(), A, 4.0 / 3.0 * kPi * a * b * c, area);
    }

    Eigen::Vector3d EllipsoidPrimitive::normalAt(const Eigen::Vector3d &p_O) const
    {
        const Eigen::Vector3d g = p_O.cwiseQuotient(semiAxes_.cwiseProduct(semiAxes_));
        const double n = g.norm();
        return n > 0.0 ? Eigen::Vector3d(g / n) : Eigen::Vector3d::UnitZ();
    }

    Eigen::Vector3d EllipsoidPrimitive::closestSurfacePoint(const Eigen::Vector3d &p_O, Eigen::Vector3d *normal_O) const
    {
        double y[3], x[3];
        for (int i = 0; i < 3; ++i)
            y[i] = std::abs(p_O[order_[i]]);
        ellipsoidClosest(sorted_, y, x);
        Eigen::Vector3d q;
        for (int i = 0; i < 3; ++i)
            q[order_[i]] = std::copysign(x[i], p_O[order_[i]]);
        if (normal_O)
            *normal_O = normalAt(q);
        return q;
    }

    double EllipsoidPrimitive::signedDistance(const Eigen::Vector3d &p_O) const
    {
        const Eigen::Vector3d q = closestSurfacePoint(p_O);
        const double d = (p_O - q).norm();
        const double implicit = p_O.cwiseQuotient(semiAxes_).squaredNorm() - 1.0;
        return implicit < 0.0 ? -d : d;
    }

    double EllipsoidPrimitive::distanceLowerBound(const Eigen::Vector3d &p_O) const
    {
        const double scale = p_O.cwiseQuotient(semiAxes_).norm();
        return (scale - 1.0) * semiAxes_.minCoeff();
    }

    Eigen::Vector3d EllipsoidPrimitive::sampleSurface(ompl::RNG &rng, Eigen::Vector3d *normal_O) const
    {
        const double a = semiAxes_[0], b = semiAxes_[1], c = semiAxes_[2];
        Eigen::Vector3d p;
        for (int attempt = 0; attempt < 10000; ++attempt)
        {
            const double u = rng.uniformReal(-1.0, 1.0);
            const double phi = rng.uniformReal(0.0, kTwoPi);
            const double s2 = std::max(0.0, 1.0 - u * u);
            const double cp = std::cos(phi), sp = std::sin(phi);
            const double s = std::sqrt(s2);
            p = Eigen::Vector3d(a * s * cp, b * s * sp, c * u);
            const double dA =
                std::sqrt(b * b * c * c * s2 * cp * cp + a * a * c * c * s2 * sp * sp + a * a * b * b * u * u);
            if (rng.uniform01() * maxAreaElement_ <= dA)
                break;
        }
        if (normal_O)
            *normal_O = normalAt(p);
        return p;
    }

    std::string EllipsoidPrimitive::describe() const
    {
        return describeShape("ellipsoid", field("a", semiAxes_[0]), field("b", semiAxes_[1]), field("c", semiAxes_[2]));
    }

    // ------------------------------------------------------------------------------------------------ Box

    BoxPrimitive::BoxPrimitive(double x, double y, double z)
      : Primitive(makeSpec(ShapeType::Box, {x, y, z}), "BoxPrimitive"), halfExtents_(0.5 * x, 0.5 * y, 0.5 * z)
    {
        const double areas[3] = {y * z, x * z, x * y};
        const double total = areas[0] + areas[1] + areas[2];
        faceAreaCdf_[0] = areas[0] / total;
        faceAreaCdf_[1] = (areas[0] + areas[1]) / total;
        faceAreaCdf_[2] = 1.0;
        setProperties(Eigen::Vector3d::Zero(), halfExtents_.norm(), x * y * z, 2.0 * total);
    }

    double BoxPrimitive::signedDistance(const Eigen::Vector3d &p_O) const
    {
        const Eigen::Vector3d q = p_O.cwiseAbs() - halfExtents_;
        return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }

    Eigen::Vector3d BoxPrimitive::closestSurfacePoint(const Eigen::Vector3d &p_O, Eigen::Vector3d *normal_O) const
    {
        const double tol = surfaceTolerance();
        const Eigen::Vector3d &h = halfExtents_;
        Eigen::Vector3d q = p_O.cwiseMax(-h).cwiseMin(h);
        int clamped = 0, clampedAxis = 0;
        for (int i = 0; i < 3; ++i)
            if (std::abs(p_O[i]) > h[i])
            {
                ++clamped;
                clampedAxis = i;
            }
        if (clamped > 0)
        {
            const Eigen::Vector3d diff = p_O - q;
            const double d = diff.norm();
            if (d > tol)
            {
                if (normal_O)
                {
                    if (clamped == 1)
                        *normal_O = std::copysign(1.0, p_O[clampedAxis]) * Eigen::Vector3d::Unit(clampedAxis);
                    else
                        *normal_O = diff / d;
                }
                return q;
            }
        }
        else
        {
            // inside: move to the nearest face
            int best = 0;
            double bestGap = h[0] - std::abs(p_O[0]);
            for (int i = 1; i < 3; ++i)
            {
                const double gap = h[i] - std::abs(p_O[i]);
                if (gap < bestGap)
                {
                    bestGap = gap;
                    best = i;
                }
            }
            q[best] = std::copysign(h[best], p_O[best]);
        }
        if (normal_O)
        {
            Eigen::Vector3d n = Eigen::Vector3d::Zero();
            for (int i = 0; i < 3; ++i)
                if (h[i] - std::abs(q[i]) <= tol)
                    n[i] = std::copysign(1.0, q[i]);
            *normal_O = n.normalized();
        }
        return q;
    }

    Eigen::Vector3d BoxPrimitive::sampleSurface(ompl::RNG &rng, Eigen::Vector3d *normal_O) const
    {
        const double pick = rng.uniform01();
        const int axis = pick < faceAreaCdf_[0] ? 0 : (pick < faceAreaCdf_[1] ? 1 : 2);
        const double sign = rng.uniform01() < 0.5 ? -1.0 : 1.0;
        Eigen::Vector3d p;
        p[axis] = sign * halfExtents_[axis];
        for (int k = 1; k <= 2; ++k)
        {
            const int j = (axis + k) % 3;
            p[j] = rng.uniformReal(-halfExtents_[j], halfExtents_[j]);
        }
        if (normal_O)
            *normal_O = sign * Eigen::Vector3d::Unit(axis);
        return p;
    }

    std::string BoxPrimitive::describe() const
    {
        return describeShape("box", field("x", 2.0 * halfExtents_[0]), field("y", 2.0 * halfExtents_[1]),
                             field("z", 2.0 * halfExtents_[2]));
    }

    // ------------------------------------------------------------------------------------------------ Capsule

    CapsulePrimitive::CapsulePrimitive(double length, double radius)
      : Primitive(makeSpec(ShapeType::Capsule, {length, radius}), "CapsulePrimitive"), length_(length), radius_(radius)
    {
        const double side = kTwoPi * radius * length;
        const double ends = 4.0 * kPi * radius * radius;
        sideAreaFraction_ = side / (side + ends);
        setProperties(Eigen::Vector3d::Zero(), 0.5 * length + radius,
                      kPi * radius * radius * length + 4.0 / 3.0 * kPi * radius * radius * radius, side + ends);
    }

    double CapsulePrimitive::signedDistance(const Eigen::Vector3d &p_O) const
    {
        const double zc = std::min(0.5 * length_, std::max(-0.5 * length_, p_O.z()));
        return (p_O - Eigen::Vector3d(0.0, 0.0, zc)).norm() - radius_;
    }

    Eigen::Vector3d CapsulePrimitive::closestSurfacePoint(const Eigen::Vector3d &p_O, Eigen::Vector3d *normal_O) const
    {
        const Eigen::Vector3d c(0.0, 0.0, std::min(0.5 * length_, std::max(-0.5 * length_, p_O.z())));
        const Eigen::Vector3d diff = p_O - c;
        const double n = diff.norm();
        const Eigen::Vector3d dir = n > 0.0 ? Eigen::Vector3d(diff / n) : Eigen::Vector3d::UnitX();
        if (normal_O)
            *normal_O = dir;
        return c + radius_ * dir;
    }

    Eigen::Vector3d CapsulePrimitive::sampleSurface(ompl::RNG &rng, Eigen::Vector3d *normal_O) const
    {
        Eigen::Vector3d dir, c = Eigen::Vector3d::Zero();
        if (rng.uniform01() < sideAreaFraction_)
        {
            c.z() = rng.uniformReal(-0.5 * length_, 0.5 * length_);
            const double phi = rng.uniformReal(0.0, kTwoPi);
            dir = Eigen::Vector3d(std::cos(phi), std::sin(phi), 0.0);
        }
        else
        {
            dir = sampleUnitVector(rng);
            c.z() = dir.z() >= 0.0 ? 0.5 * length_ : -0.5 * length_;
        }
        if (normal_O)
            *normal_O = dir;
        return c + radius_ * dir;
    }

    std::string CapsulePrimitive::describe() const
    {
        return describeShape("capsule", field("l", length_), field("r", radius_));
    }

    // ------------------------------------------------------------------------------------------------ Frustum

    FrustumPrimitive::FrustumPrimitive(ShapeSpec spec, const std::string &context, double height, double bottomRadius,
                                       double topRadius)
      : Primitive(std::move(spec), context), height_(height), bottomRadius_(bottomRadius), topRadius_(topRadius)
    {
        const double h = height_, rb = bottomRadius_, rt = topRadius_;
        slant_ = std::hypot(h, rb - rt);
        sideNormal_ = Eigen::Vector2d(h, rb - rt) / slant_;
        rimBottomNormal_ = (sideNormal_ + Eigen::Vector2d(0.0, -1.0)).normalized();
        rimTopNormal_ = hasApex() ? Eigen::Vector2d(0.0, 1.0) : (sideNormal_ + Eigen::Vector2d(0.0, 1.0)).normalized();

        const double bottom = kPi * rb * rb, top = kPi * rt * rt, side = kPi * (rb + rt) * slant_;
        const double area = bottom + top + side;
        areaCdf_[0] = bottom / area;
        areaCdf_[1] = (bottom + side) / area;
        const double sumSq = rb * rb + rb * rt + rt * rt;
        const double zc = h * (rt - rb) * (rt + rb) / (4.0 * sumSq);
        const double charLength = std::max(std::hypot(rb, -0.5 * h - zc), std::hypot(rt, 0.5 * h - zc));
        setProperties(Eigen::Vector3d(0.0, 0.0, zc), charLength, kPi * h * sumSq / 3.0, area);
    }

    double FrustumPrimitive::solveProfile(double r, double z, Eigen::Vector2d &q, Eigen::Vector2d &n) const
    {
        const double h2 = 0.5 * height_, rb = bottomRadius_, rt = topRadius_;
        const Eigen::Vector2d p(r, z);
        // bottom cap (0,-h/2)-(rb,-h/2)
        const bool bottomAtRim = r >= rb;
        Eigen::Vector2d best(std::min(r, rb), -h2);
        double bestD2 = (p - best).squaredNorm();
        int segment = 0;
        bool atRim = bottomAtRim;
        // side (rb,-h/2)-(rt,h/2)
        {
            const Eigen::Vector2d a(rb, -h2), v(rt - rb, height_);
            const double t = (p - a).dot(v) / v.squaredNorm();
            const double tc = std::min(1.0, std::max(0.0, t));
            const Eigen::Vector2d c = a + tc * v;
            const double d2 = (p - c).squaredNorm();
            if (d2 < bestD2)
            {
                best = c;
                bestD2 = d2;
                segment = 1;
                atRim = t <= 0.0 || t >= 1.0;
            }
        }
        // top cap (rt,h/2)-(0,h/2)
        if (!hasApex())
        {
            const Eigen::Vector2d c(std::min(r, rt), h2);
            const double d2 = (p - c).squaredNorm();
            if (d2 < bestD2)
            {
                best = c;
                bestD2 = d2;
                segment = 2;
                atRim = r >= rt;
            }
        }
        const bool inside = z > -h2 && z < h2 && (p - Eigen::Vector2d(rb, -h2)).dot(sideNormal_) < 0.0;
        const double d = std::sqrt(bestD2);
        const double tol = surfaceTolerance();
        q = best;
        const Eigen::Vector2d rimBottom(rb, -h2), rimTop(rt, h2);
        if ((p - rimBottom).norm() <= tol)
        {
            q = rimBottom;
            n = rimBottomNormal_;
        }
        else if ((p - rimTop).norm() <= tol)
        {
            q = rimTop;
            n = rimTopNormal_;
        }
        else if (atRim && !inside && d > tol)
            n = (p - best) / d;
        else if (segment == 0)
            n = Eigen::Vector2d(0.0, -1.0);
        else if (segment == 1)
            n = sideNormal_;
        else
            n = Eigen::Vector2d(0.0, 1.0);
        return inside ? -d : d;
    }

    double FrustumPrimitive::signedDistance(const Eigen::Vector3d &p_O) const
    {
        Eigen::Vector2d q, n;
        return solveProfile(std::hypot(p_O.x(), p_O.y()), p_O.z(), q, n);
    }

    double FrustumPrimitive::distanceLowerBound(const Eigen::Vector3d &p_O) const
    {
        // the solid of revolution's distance is the profile's; a convex polygon's is at least that to each edge line
        const double h2 = 0.5 * height_;
        const double r = std::sqrt(p_O.x() * p_O.x() + p_O.y() * p_O.y());
        const double side = (r - bottomRadius_) * sideNormal_.x() + (p_O.z() + h2) * sideNormal_.y();
        return std::max(std::max(p_O.z() - h2, -h2 - p_O.z()), side);
    }

    Eigen::Vector3d FrustumPrimitive::closestSurfacePoint(const Eigen::Vector3d &p_O, Eigen::Vector3d *normal_O) const
    {
        const double r = std::hypot(p_O.x(), p_O.y());
        Eigen::Vector2d q, n;
        solveProfile(r, p_O.z(), q, n);
        const double ux = r > 0.0 ? p_O.x() / r : 1.0;
        const double uy = r > 0.0 ? p_O.y() / r : 0.0;
        if (normal_O)
            *normal_O = Eigen::Vector3d(n.x() * ux, n.x() * uy, n.y());
        return {q.x() * ux, q.x() * uy, q.y()};
    }

    Eigen::Vector3d FrustumPrimitive::sampleSurface(ompl::RNG &rng, Eigen::Vector3d *normal_O) const
    {
        const double h2 = 0.5 * height_, rb = bottomRadius_, rt = topRadius_;
        const double pick = rng.uniform01();
        const double u = rng.uniform01();
        const double phi = rng.uniformReal(0.0, kTwoPi);
        const double c = std::cos(phi), s = std::sin(phi);
        Eigen::Vector3d p, n;
        if (pick < areaCdf_[0])
        {
            const double rho = rb * std::sqrt(u);
            p = Eigen::Vector3d(rho * c, rho * s, -h2);
            n = -Eigen::Vector3d::UnitZ();
        }
        else if (pick < areaCdf_[1])
        {
            // fraction t along the generatrix, density proportional to the radius (inverse CDF, rationalised)
            const double t = u * (rb + rt) / (rb + std::sqrt(rb * rb + u * (rt * rt - rb * rb)));
            const double rho = rb + (rt - rb) * t;
            p = Eigen::Vector3d(rho * c, rho * s, -h2 + height_ * t);
            n = Eigen::Vector3d(sideNormal_.x() * c, sideNormal_.x() * s, sideNormal_.y());
        }
        else
        {
            const double rho = rt * std::sqrt(u);
            p = Eigen::Vector3d(rho * c, rho * s, h2);
            n = Eigen::Vector3d::UnitZ();
        }
        if (normal_O)
            *normal_O = n;
        return p;
    }

    CylinderPrimitive::CylinderPrimitive(double height, double radius)
      : FrustumPrimitive(makeSpec(ShapeType::Cylinder, {height, radius}), "CylinderPrimitive", height, radius, radius)
    {
    }

    std::string CylinderPrimitive::describe() const
    {
        return describeShape("cylinder", field("h", height()), field("r", radius()));
    }

    ConePrimitive::ConePrimitive(double height, double radius)
      : FrustumPrimitive(makeSpec(ShapeType::Cone, {height, radius}), "ConePrimitive", height, radius, 0.0)
    {
    }

    std::string ConePrimitive::describe() const
    {
        return describeShape("cone", field("h", height()), field("r", radius()));
    }

    TruncatedConePrimitive::TruncatedConePrimitive(double height, double bottomRadius, double topRadius)
      : FrustumPrimitive(makeSpec(ShapeType::TruncatedCone, {height, bottomRadius, topRadius}),
                         "TruncatedConePrimitive", height, bottomRadius, topRadius)
    {
    }

    std::string TruncatedConePrimitive::describe() const
    {
        return describeShape("truncated_cone", field("h", height()), field("rb", bottomRadius()),
                             field("rt", topRadius()));
    }
}  // namespace ompl_grasp
