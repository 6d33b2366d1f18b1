/* ompl_grasp: PCA frames, Levenberg-Marquardt primitive fits on exact signed distances, qhull convex hulls. */
#include "PrimitiveFit.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/Cholesky>

#include <libqhull_r/qhull_ra.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/goals/Primitive.h"

namespace ompl_grasp
{
    namespace detail
    {
        namespace
        {
            constexpr int kMaxParams = 9;
            constexpr double kPi = 3.14159265358979323846;
            using Mat = Eigen::Matrix<double, kMaxParams, kMaxParams>;
            using Vec = Eigen::Matrix<double, kMaxParams, 1>;

            /** A candidate under refinement: pose of P in O and dimensions (ShapeSpec order). */
            struct Model
            {
                ShapeType type{ShapeType::Box};
                Eigen::Matrix3d R{Eigen::Matrix3d::Identity()};
                Eigen::Vector3d t{Eigen::Vector3d::Zero()};
                double dims[3]{0.0, 0.0, 0.0};
                int dimCount{0};
            };

            ShapeSpec specOf(const Model &m)
            {
                ShapeSpec spec;
                spec.type = m.type;
                spec.dimensions.assign(m.dims, m.dims + m.dimCount);
                return spec;
            }

            /** d(distance)/d(dimension) at the closest point q with outward normal n (both in P): minus the
                normal component of the velocity of the surface point q when the dimension grows. */
            void dimensionGradient(const Model &m, const Eigen::Vector3d &q, const Eigen::Vector3d &n, double eps,
                                   double *g)
            {
                switch (m.type)
                {
                    case ShapeType::Box:
                        for (int i = 0; i < 3; ++i)
                        {
                            const double h = 0.5 * m.dims[i];
                            g[i] = std::abs(q[i]) >= h - eps ? -0.5 * n[i] * (q[i] >= 0.0 ? 1.0 : -1.0) : 0.0;
                        }
                        return;
                    case ShapeType::Sphere:
                        g[0] = -1.0;
                        return;
                    case ShapeType::Ellipsoid:
                        for (int i = 0; i < 3; ++i)
                            g[i] = -n[i] * q[i] / m.dims[i];
                        return;
                    case ShapeType::Capsule:
                    {
                        const double half = 0.5 * m.dims[0];
                        g[1] = -1.0;  // every surface point moves outward along its normal by the radius change
                        g[0] = std::abs(q.z()) > half ? -0.5 * std::abs(n.z()) : 0.0;
                        return;
                    }
                    default:
                        break;
                }
                // solids of revolution with a straight generatrix: (h, rb, rt) in the meridian plane
                const double h = m.dims[0];
                const double rb = m.dims[1];
                const double rt = m.type == ShapeType::Cylinder ? rb : (m.type == ShapeType::Cone ? 0.0 : m.dims[2]);
                const double qr = std::sqrt(q.x() * q.x() + q.y() * q.y());
                const double nr = qr > 0.0 ? (n.x() * q.x() + n.y() * q.y()) / qr : 0.0;
                const double nz = n.z();
                double gh, grb = 0.0, grt = 0.0;
                if (q.z() <= -0.5 * h + eps && qr < rb - eps)
                    gh = 0.5 * nz;  // bottom cap point moves by (0, -1/2) per unit of h
                else if (q.z() >= 0.5 * h - eps && qr < rt - eps)
                    gh = -0.5 * nz;  // top cap: (0, +1/2)
                else
                {
                    // side point at t in [0, 1] from the bottom rim: (rb + t (rt - rb), -h/2 + t h)
                    const double t = std::clamp((q.z() + 0.5 * h) / h, 0.0, 1.0);
                    gh = -nz * (t - 0.5);
                    grb = -nr * (1.0 - t);
                    grt = -nr * t;
                }
                g[0] = gh;
                if (m.type == ShapeType::Cylinder)
                    g[1] = grb + grt;
                else
                {
                    g[1] = grb;
                    if (m.type == ShapeType::TruncatedCone)
                        g[2] = grt;
                }
            }

            /** Sum of squared residuals over \a points, and the Gauss-Newton system in the parameters
                (local translation, local rotation, log dimensions). */
            double evaluate(const Model &m, const Primitive &prim, const std::vector<Eigen::Vector3d> &points,
                            double eps, double huber, Mat &JtJ, Vec &Jtr)
            {
                const int np = 6 + m.dimCount;
                JtJ.setZero();
                Jtr.setZero();
                double cost = 0.0;
                Vec row = Vec::Zero();
                double g[3];
                for (const auto &x : points)
                {
                    const Eigen::Vector3d p = m.R.transpose() * (x - m.t);
                    Eigen::Vector3d n;
                    const Eigen::Vector3d q = prim.closestSurfacePoint(p, &n);
                    const double r = (p - q).dot(n);
                    row.segment<3>(0) = -n;
                    row.segment<3>(3) = -p.cross(n);
                    dimensionGradient(m, q, n, eps, g);
                    for (int j = 0; j < m.dimCount; ++j)
                        row[6 + j] = g[j] * m.dims[j];
                    // Huber: quadratic up to the threshold, linear beyond (IRLS weight huber / |r|)
                    const double a = std::abs(r);
                    const double w = a <= huber ? 1.0 : huber / a;
                    cost += a <= huber ? r * r : 2.0 * huber * a - huber * huber;
                    JtJ.topLeftCorner(np, np).noalias() += w * row.head(np) * row.head(np).transpose();
                    Jtr.head(np) += w * r * row.head(np);
                }
                return cost;
            }

            bool dimsValid(const Model &m, double minDim)
            {
                for (int i = 0; i < m.dimCount; ++i)
                    if (!std::isfinite(m.dims[i]) || m.dims[i] < minDim)
                        return false;
                return true;
            }

            /** Levenberg-Marquardt refinement of \a m on \a points. */
            void refine(Model &m, const std::vector<Eigen::Vector3d> &points, double size, int maxIterations,
                        double huber)
            {
                const double eps = 1e-9 * size;
                const double minDim = 1e-6 * size;
                const int np = 6 + m.dimCount;
                Mat JtJ, JtJTrial;
                Vec Jtr, JtrTrial;
                PrimitivePtr prim = Primitive::create(specOf(m));
                double cost = evaluate(m, *prim, points, eps, huber, JtJ, Jtr);
                double lambda = 1e-3;
                for (int it = 0; it < maxIterations; ++it)
                {
                    Eigen::MatrixXd A = JtJ.topLeftCorner(np, np);
                    const double floor = 1e-9 * A.trace() / np + 1e-300;
                    for (int i = 0; i < np; ++i)
                        A(i, i) += lambda * (A(i, i) + floor) + floor;
                    const Eigen::VectorXd step = -A.ldlt().solve(Jtr.head(np));
                    if (!step.allFinite())
                        break;
                    Model trial = m;
                    trial.t = m.t + m.R * step.segment<3>(0);
                    const Eigen::Vector3d w = step.segment<3>(3);
                    const double angle = w.norm();
                    if (angle > 0.0)
                    {
                        const Eigen::Quaterniond qr(m.R * Eigen::AngleAxisd(std::min(angle, 0.5), w / angle));
                        trial.R = qr.normalized().toRotationMatrix();
                    }
                    for (int j = 0; j < m.dimCount; ++j)
                        trial.dims[j] = m.dims[j] * std::exp(std::clamp(step[6 + j], -0.5, 0.5));
                    bool accepted = false;
                    if (dimsValid(trial, minDim))
                    {
                        PrimitivePtr trialPrim = Primitive::create(specOf(trial));
                        const double trialCost = evaluate(trial, *trialPrim, points, eps, huber, JtJTrial, JtrTrial);
                        if (trialCost < cost)
                        {
                            const double decrease = (cost - trialCost) / std::max(cost, 1e-300);
                            m = trial;
                            prim = trialPrim;
                            cost = trialCost;
                            JtJ = JtJTrial;
                            Jtr = JtrTrial;
                            lambda = std::max(lambda / 3.0, 1e-9);
                            accepted = true;
                            if (decrease < 1e-5)
                                break;
                        }
                    }
                    if (!accepted)
                    {
                        lambda *= 6.0;
                        if (lambda > 1e8)
                            break;
                    }
                }
            }

            /** Columns (a, b, axis): a right-handed frame whose z is column k of R. */
            Eigen::Matrix3d axisFrame(const Eigen::Matrix3d &R, int k)
            {
                Eigen::Matrix3d F;
                F.col(0) = R.col((k + 1) % 3);
                F.col(1) = R.col((k + 2) % 3);
                F.col(2) = R.col(k);
                return F;
            }

            /** Initial solid of revolution about axis k of the principal frame: centre from a circle fit of the
                middle 60 % (along the axis), radius profile r(z) = a + b z fitted to the largest radial distance
                per slab. Writes F (z = axis), the centre c, height h and the end radii rb (z = -h/2), rt. */
            void revolutionGuess(const std::vector<Eigen::Vector3d> &points, const PrincipalFrame &frame,
                                 const Eigen::Matrix3d &F, Eigen::Vector3d &c, double &h, double &rb, double &rt)
            {
                double zlo = std::numeric_limits<double>::infinity(), zhi = -zlo;
                for (const auto &x : points)
                {
                    const double z = F.col(2).dot(x - frame.mean);
                    zlo = std::min(zlo, z);
                    zhi = std::max(zhi, z);
                }
                h = std::max(zhi - zlo, 1e-6 * frame.size);
                // algebraic circle fit u^2 + v^2 = 2 cu u + 2 cv v + e on the middle of the axis
                Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
                Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
                std::size_t used = 0;
                for (const auto &x : points)
                {
                    const Eigen::Vector3d l = F.transpose() * (x - frame.mean);
                    if (l.z() < zlo + 0.2 * h || l.z() > zhi - 0.2 * h)
                        continue;
                    const Eigen::Vector3d a(2.0 * l.x(), 2.0 * l.y(), 1.0);
                    AtA += a * a.transpose();
                    Atb += a * (l.x() * l.x() + l.y() * l.y());
                    ++used;
                }
                Eigen::Vector2d centre2 = Eigen::Vector2d::Zero();
                if (used >= 3)
                {
                    const Eigen::Vector3d s = AtA.ldlt().solve(Atb);
                    if (s.allFinite() && s.head<2>().norm() < frame.size)
                        centre2 = s.head<2>();
                }
                // largest radial distance per slab, then a line through them
                constexpr int kSlabs = 8;
                double slabMax[kSlabs];
                std::fill(slabMax, slabMax + kSlabs, -1.0);
                for (const auto &x : points)
                {
                    const Eigen::Vector3d l = F.transpose() * (x - frame.mean);
                    const int s = std::clamp(static_cast<int>((l.z() - zlo) / h * kSlabs), 0, kSlabs - 1);
                    slabMax[s] = std::max(slabMax[s], (l.head<2>() - centre2).norm());
                }
                double sw = 0, sz = 0, sr = 0, szz = 0, szr = 0;
                for (int s = 0; s < kSlabs; ++s)
                {
                    if (slabMax[s] < 0.0)
                        continue;
                    const double z = (s + 0.5) / kSlabs * h - 0.5 * h;
                    sw += 1;
                    sz += z;
                    sr += slabMax[s];
                    szz += z * z;
                    szr += z * slabMax[s];
                }
                double a0 = sr / std::max(sw, 1.0), b0 = 0.0;
                const double det = sw * szz - sz * sz;
                if (sw >= 2 && det > 0.0)
                {
                    b0 = (sw * szr - sz * sr) / det;
                    a0 = (sr - b0 * sz) / sw;
                }
                const double rmin = 0.02 * frame.size;
                rb = std::max(a0 - 0.5 * h * b0, rmin);
                rt = std::max(a0 + 0.5 * h * b0, rmin);
                c = frame.mean + F * Eigen::Vector3d(centre2.x(), centre2.y(), 0.5 * (zlo + zhi));
            }

            /** rms (trimmed) and p95 of the exact signed distances of \a points; returns the primitive's volume. */
            double measure(const Model &m, const std::vector<Eigen::Vector3d> &points, double outlierFraction,
                           std::vector<double> &scratch, PrimitiveFitResult &out)
            {
                const PrimitivePtr prim = Primitive::create(specOf(m));
                scratch.resize(points.size());
                for (std::size_t i = 0; i < points.size(); ++i)
                    scratch[i] = std::abs(prim->signedDistance(m.R.transpose() * (points[i] - m.t)));
                distanceStatistics(scratch, outlierFraction, out.fitRms, out.fitP95);
                out.shape = specOf(m);
                out.X_OP.linear() = m.R;
                out.X_OP.translation() = m.t;
                return prim->volume();
            }
        }  // namespace

        void distanceStatistics(std::vector<double> &d, double outlierFraction, double &rms, double &p95)
        {
            const std::size_t n = d.size();
            const std::size_t keep =
                std::max<std::size_t>(1, n - static_cast<std::size_t>(std::floor(outlierFraction * n)));
            if (keep < n)
                std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(keep), d.end());
            double sum = 0.0;
            for (std::size_t i = 0; i < keep; ++i)
                sum += d[i] * d[i];
            rms = std::sqrt(sum / static_cast<double>(keep));
            const std::size_t k = std::min(n - 1, static_cast<std::size_t>(std::ceil(0.95 * n)) - 1);
            if (k < keep)
                std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(k),
                                 d.begin() + static_cast<std::ptrdiff_t>(keep));
            else
                std::nth_element(d.begin() + static_cast<std::ptrdiff_t>(keep),
                                 d.begin() + static_cast<std::ptrdiff_t>(k), d.end());
            p95 = d[k];
        }

        int categoryDof(ShapeType type)
        {
            switch (type)
            {
                case ShapeType::Sphere:
                    return 4;
                case ShapeType::Cylinder:
                case ShapeType::Capsule:
                case ShapeType::Cone:
                    return 7;
                case ShapeType::TruncatedCone:
                    return 8;
                default:
                    return 9;
            }
        }

        PrincipalFrame principalFrame(const std::vector<Eigen::Vector3d> &points, const std::string &context)
        {
            PrincipalFrame f;
            if (points.empty())
                throwError(context, ": no points");
            for (const auto &p : points)
                f.mean += p;
            f.mean /= static_cast<double>(points.size());
            Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
            for (const auto &p : points)
            {
                const Eigen::Vector3d d = p - f.mean;
                C.noalias() += d * d.transpose();
            }
            C /= static_cast<double>(points.size());
            const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
            const Eigen::Vector3d ev = eig.eigenvalues().cwiseMax(0.0);  // ascending
            const double s0 = std::sqrt(ev[2]), s1 = std::sqrt(ev[1]), s2 = std::sqrt(ev[0]);
            if (!(s0 > 1e-9))
                throwError(context, ": degenerate object: all points coincide (spread ", s0, " m)");
            if (s1 < 1e-6 * s0 || s1 < 1e-9)
                throwError(context, ": degenerate object: the points are collinear (spread across ", s1,
                           " m, along ", s0, " m)");
            if (s2 < 1e-6 * s0 || s2 < 1e-9)
                throwError(context, ": degenerate object: the points are coplanar (thickness ", s2, " m, extent ",
                           s0, " m)");
            f.sigma = Eigen::Vector3d(s0, s1, s2);
            f.R.col(0) = eig.eigenvectors().col(2);
            f.R.col(1) = eig.eigenvectors().col(1);
            f.R.col(2) = f.R.col(0).cross(f.R.col(1)).normalized();
            f.lo.setConstant(std::numeric_limits<double>::infinity());
            f.hi.setConstant(-std::numeric_limits<double>::infinity());
            for (const auto &p : points)
            {
                const Eigen::Vector3d l = f.R.transpose() * (p - f.mean);
                f.lo = f.lo.cwiseMin(l);
                f.hi = f.hi.cwiseMax(l);
            }
            f.centre = f.mean + f.R * (0.5 * (f.lo + f.hi));
            f.size = (f.hi - f.lo).maxCoeff();
            return f;
        }

        std::vector<PrimitiveFitResult> fitAllCategories(const std::vector<Eigen::Vector3d> &points,
                                                         const std::vector<Eigen::Vector3d> &refinePoints,
                                                         const PrincipalFrame &frame, double hullVolume,
                                                         const AbstractionOptions &options)
        {
            const double size = frame.size;
            const double minDim = 0.01 * size;
            // every start is refined and scored on the refinement subset; the best start of each category is
            // then measured on all the points
            std::vector<double> scratch;
            auto scoreOf = [&](const Model &m, const std::vector<Eigen::Vector3d> &on, PrimitiveFitResult &r)
            {
                const double volume = measure(m, on, options.outlierFraction, scratch, r);
                const double excess = hullVolume > 0.0 ? std::max(0.0, volume / hullVolume - 1.0) : 0.0;
                r.score = (r.fitRms + 0.5 * r.fitP95) / size * (1.0 + options.complexityWeight * categoryDof(m.type)) +
                          options.volumeWeight * std::min(excess, 10.0);
                r.withinTolerance = r.fitRms <= options.maxRms * size && r.fitP95 <= options.maxP95 * size;
            };
            Model bestModel[7];
            double bestScore[7];
            std::fill(bestScore, bestScore + 7, std::numeric_limits<double>::infinity());
            auto consider = [&](Model m, double *scoreOut = nullptr)
            {
                refine(m, refinePoints, size, options.maxIterations, options.robustScale * size);
                PrimitiveFitResult r;
                scoreOf(m, refinePoints, r);
                const int slot = static_cast<int>(m.type);
                if (r.score < bestScore[slot])
                {
                    bestScore[slot] = r.score;
                    bestModel[slot] = m;
                }
                if (scoreOut)
                    *scoreOut = r.score;
                return m;
            };
            const Eigen::Vector3d half = (0.5 * (frame.hi - frame.lo)).cwiseMax(minDim);

            {  // sphere: algebraic fit |p|^2 = 2 c . p + e
                Eigen::Matrix4d AtA = Eigen::Matrix4d::Zero();
                Eigen::Vector4d Atb = Eigen::Vector4d::Zero();
                for (const auto &x : refinePoints)
                {
                    const Eigen::Vector3d l = x - frame.mean;
                    const Eigen::Vector4d a(2.0 * l.x(), 2.0 * l.y(), 2.0 * l.z(), 1.0);
                    AtA += a * a.transpose();
                    Atb += a * l.squaredNorm();
                }
                const Eigen::Vector4d s = AtA.ldlt().solve(Atb);
                Model m;
                m.type = ShapeType::Sphere;
                m.dimCount = 1;
                const double r2 = s[3] + s.head<3>().squaredNorm();
                if (s.allFinite() && r2 > minDim * minDim && std::sqrt(r2) < size && s.head<3>().norm() < size)
                {
                    m.t = frame.mean + s.head<3>();
                    m.dims[0] = std::sqrt(r2);
                }
                else
                {
                    m.t = frame.centre;
                    m.dims[0] = half.mean();
                }
                consider(m);
            }
            {  // ellipsoid and box in the principal frame
                Model m;
                m.R = frame.R;
                m.t = frame.centre;
                m.dimCount = 3;
                m.type = ShapeType::Ellipsoid;
                for (int i = 0; i < 3; ++i)
                    m.dims[i] = half[i];
                consider(m);
                // box: the principal frame, and turned by 45 deg about each principal axis (a box's principal axes
                // are ill-defined when two sides are nearly equal or part of it is missing)
                m.type = ShapeType::Box;
                for (int turn = -1; turn < 3; ++turn)
                {
                    Model b = m;
                    if (turn >= 0)
                        b.R = frame.R * Eigen::AngleAxisd(0.25 * kPi, Eigen::Vector3d::Unit(turn)).toRotationMatrix();
                    const Eigen::Matrix3d Rb = b.R;
                    Eigen::Vector3d blo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
                    Eigen::Vector3d bhi = -blo;
                    for (const auto &x : refinePoints)
                    {
                        const Eigen::Vector3d l = Rb.transpose() * (x - frame.mean);
                        blo = blo.cwiseMin(l);
                        bhi = bhi.cwiseMax(l);
                    }
                    b.t = frame.mean + Rb * (0.5 * (blo + bhi));
                    for (int i = 0; i < 3; ++i)
                        b.dims[i] = std::max(bhi[i] - blo[i], 2.0 * minDim);
                    consider(b);
                }
            }
            // solids of revolution: a cylinder about each candidate axis, then the other three categories about the
            // principal axes and the best diagonal (below) whose cylinder scored within kAxisFactor of the best one
            // (a cylinder about the wrong axis is far worse; this saves about a third of the fits on most objects)
            constexpr double kAxisFactor = 1.5;
            struct AxisStart
            {
                Eigen::Matrix3d F;
                Eigen::Vector3d c;
                double h, rb, rt, r, score;
                Model cylinder;
            };
            // axes of revolution tried: the principal axes; where two principal spreads are within 15 % of each other
            // (the axes in their plane are ill-defined) also the two diagonals of that plane, and where all three
            // are, the four diagonals of the principal box
            std::vector<Eigen::Matrix3d> frames;
            for (int k = 0; k < 3; ++k)
                frames.push_back(axisFrame(frame.R, k));
            auto addAxis = [&](const Eigen::Vector3d &direction)
            {
                const Eigen::Vector3d z = (frame.R * direction).normalized();
                Eigen::Matrix3d F;
                F.col(2) = z;
                F.col(0) = z.unitOrthogonal();
                F.col(1) = z.cross(F.col(0));
                frames.push_back(F);
            };
            auto close = [&](int i, int j)
            { return std::min(frame.sigma[i], frame.sigma[j]) > 0.85 * std::max(frame.sigma[i], frame.sigma[j]); };
            for (int i = 0; i < 3; ++i)
                for (int j = i + 1; j < 3; ++j)
                    if (close(i, j))
                    {
                        Eigen::Vector3d d = Eigen::Vector3d::Zero();
                        d[i] = 1.0;
                        d[j] = 1.0;
                        addAxis(d);
                        d[j] = -1.0;
                        addAxis(d);
                    }
            if (close(0, 1) && close(1, 2) && close(0, 2))
                for (const Eigen::Vector3d &d : {Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(1, 1, -1),
                                                Eigen::Vector3d(1, -1, 1), Eigen::Vector3d(-1, 1, 1)})
                    addAxis(d);
            std::vector<AxisStart> axes(frames.size());
            double bestAxis = std::numeric_limits<double>::infinity();
            for (std::size_t k = 0; k < frames.size(); ++k)
            {
                AxisStart &a = axes[k];
                a.F = frames[k];
                revolutionGuess(refinePoints, frame, a.F, a.c, a.h, a.rb, a.rt);
                a.r = std::max(0.5 * (a.rb + a.rt), minDim);
                Model m;
                m.R = a.F;
                m.t = a.c;
                m.dimCount = 2;
                m.type = ShapeType::Cylinder;
                m.dims[0] = a.h;
                m.dims[1] = a.r;
                a.cylinder = consider(m, &a.score);
                bestAxis = std::min(bestAxis, a.score);
            }
            // the principal axes go on, and of the diagonals the one with the best cylinder
            std::vector<std::size_t> order = {0, 1, 2};
            std::size_t bestDiagonal = 0;
            for (std::size_t k = 3; k < axes.size(); ++k)
                if (bestDiagonal == 0 || axes[k].score < axes[bestDiagonal].score)
                    bestDiagonal = k;
            if (bestDiagonal != 0)
                order.push_back(bestDiagonal);
            for (const std::size_t k : order)
            {
                const AxisStart &a = axes[k];
                if (a.score > kAxisFactor * bestAxis)
                    continue;
                const Eigen::Matrix3d &F = a.F;
                const Eigen::Vector3d &c = a.c;
                const double h = a.h, rb = a.rb, rt = a.rt, r = a.r;
                const Model &cylinder = a.cylinder;
                Model m;
                m.R = F;
                m.t = c;
                m.dimCount = 2;
                m.type = ShapeType::Capsule;
                m.dims[0] = std::max(h - 2.0 * r, 0.1 * r);
                m.dims[1] = r;
                consider(m);
                // truncated cone from the profile, and from the fitted cylinder
                Model frustum = m;
                frustum.type = ShapeType::TruncatedCone;
                frustum.dimCount = 3;
                frustum.dims[0] = h;
                frustum.dims[1] = std::max(rb, minDim);
                frustum.dims[2] = std::max(rt, minDim);
                const Model fitted = consider(frustum);
                frustum = cylinder;
                frustum.type = ShapeType::TruncatedCone;
                frustum.dimCount = 3;
                frustum.dims[2] = frustum.dims[1];
                consider(frustum);
                // cone: the base at the wider end (the frame flipped about its x axis when the top is wider), from
                // the profile and from the fitted truncated cone extended to its apex
                Model cone = m;
                cone.type = ShapeType::Cone;
                cone.dims[0] = h;
                cone.dims[1] = std::max(std::max(rb, rt), minDim);
                if (rt > rb)
                {
                    cone.R.col(1) = -F.col(1);
                    cone.R.col(2) = -F.col(2);
                }
                consider(cone);
                const double fh = fitted.dims[0], frb = fitted.dims[1], frt = fitted.dims[2];
                if (std::abs(frb - frt) > 0.05 * std::max(frb, frt))
                {
                    cone = fitted;
                    cone.type = ShapeType::Cone;
                    cone.dimCount = 2;
                    const double big = std::max(frb, frt), small = std::min(frb, frt);
                    const double coneHeight = fh * big / (big - small);
                    if (frt > frb)
                    {
                        cone.R.col(1) = -fitted.R.col(1);
                        cone.R.col(2) = -fitted.R.col(2);
                    }
                    // the base stays where the wider end of the frustum is
                    const Eigen::Vector3d base = fitted.t - 0.5 * fh * cone.R.col(2);
                    cone.t = base + 0.5 * coneHeight * cone.R.col(2);
                    cone.dims[0] = std::min(coneHeight, 4.0 * size);
                    cone.dims[1] = big;
                    consider(cone);
                }
            }
            std::vector<PrimitiveFitResult> best(7);
            for (int i = 0; i < 7; ++i)
                if (bestScore[i] < std::numeric_limits<double>::infinity())
                    scoreOf(bestModel[i], points, best[i]);
                else
                    best[i].score = std::numeric_limits<double>::infinity();
            return best;
        }

        namespace
        {
            FILE *quietFile()
            {
                static FILE *const f = std::fopen("/dev/null", "w");
                return f != nullptr ? f : stderr;
            }
        }  // namespace

        Hull convexHull(const std::vector<Eigen::Vector3d> &points, bool wantVertices, bool wantPlanes)
        {
            Hull hull;
            if (points.size() < 4)
                return hull;
            std::vector<double> coords(3 * points.size());
            for (std::size_t i = 0; i < points.size(); ++i)
                for (int j = 0; j < 3; ++j)
                    coords[3 * i + j] = points[i][j];
            qhT qhStorage;
            qhT *qh = &qhStorage;
            char command[] = "qhull";
            FILE *err = quietFile();
            qh_zero(qh, err);
            const int exitCode = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False, command,
                                              nullptr, err);
            if (exitCode == 0)
            {
                hull.ok = true;
                qh_getarea(qh, qh->facet_list);
                hull.volume = qh->totvol;
                if (wantPlanes)
                {
                    facetT *facet;
                    FORALLfacets
                    {
                        hull.planes.emplace_back(facet->normal[0], facet->normal[1], facet->normal[2], facet->offset);
                    }
                }
                if (wantVertices)
                {
                    vertexT *vertex;
                    FORALLvertices
                    {
                        hull.vertices.emplace_back(vertex->point[0], vertex->point[1], vertex->point[2]);
                    }
                }
            }
            qh_freeqhull(qh, !qh_ALL);
            int curLong = 0;
            int totLong = 0;
            qh_memfreeshort(qh, &curLong, &totLong);
            return hull;
        }
    }  // namespace detail
}  // namespace ompl_grasp
