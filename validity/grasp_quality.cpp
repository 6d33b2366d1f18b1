/* ompl_grasp: contact validation and frames, grasp matrix, Harada ellipsoid quality, shared helpers. */
#include "ompl_grasp/validity/grasp_quality.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include <Eigen/Eigenvalues>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/validity/detail/grasp_quality_detail.h"

namespace ompl_grasp
{
    namespace
    {
        /** A normal shorter than this is treated as zero (most likely uninitialised). */
        constexpr double kMinNormalNorm = 1e-6;
        /** A tangent whose component orthogonal to n is shorter than this times |tangent| is parallel. */
        constexpr double kMinTangentFraction = 1e-6;

        bool isFinite(const Eigen::Vector3d &v)
        {
            return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
        }

        struct Vec3Printer
        {
            const Eigen::Vector3d &v;
        };

        std::ostream &operator<<(std::ostream &os, const Vec3Printer &p)
        {
            return os << "(" << p.v.x() << ", " << p.v.y() << ", " << p.v.z() << ")";
        }

        /** Frame of one contact; \a prefix names the contact in messages ("contacts[3]"). */
        detail::ContactFrameData makeFrame(const Contact &c, const char *function, const char *prefix,
                                           std::size_t index, bool indexed)
        {
            auto fail = [&](const char *field, const std::string &what) {
                if (indexed)
                    throwError(function, ": ", prefix, "[", index, "].", field, ": ", what);
                throwError(function, ": ", prefix, ".", field, ": ", what);
            };
            auto text = [](const auto &...parts) {
                std::ostringstream os;
                os.precision(17);
                (os << ... << parts);
                return os.str();
            };
            if (!isFinite(c.position))
                fail("position", text("must be finite, got ", Vec3Printer{c.position}));
            if (!isFinite(c.normal))
                fail("normal", text("must be finite and non-zero, got ", Vec3Printer{c.normal}));
            if (!std::isfinite(c.mu) || c.mu < 0.0)
                fail("mu", text("must be finite and >= 0, got ", c.mu));
            if (!isFinite(c.tangent))
                fail("tangent", text("must be finite (zero selects the automatic tangent), got ",
                                     Vec3Printer{c.tangent}));
            const double len = c.normal.norm();
            if (!(len >= kMinNormalNorm))
                fail("normal", text("must be non-zero (norm >= ", kMinNormalNorm, "), got ", Vec3Printer{c.normal}));
            detail::ContactFrameData f;
            f.p = c.position;
            f.n = c.normal / len;
            f.mu = c.mu;
            const double tangentLen = c.tangent.norm();
            if (tangentLen > 0.0)
            {
                Eigen::Vector3d t = c.tangent - c.tangent.dot(f.n) * f.n;
                const double tl = t.norm();
                if (!(tl > kMinTangentFraction * tangentLen))
                    fail("tangent", text("must not be parallel to the normal, got ", Vec3Printer{c.tangent}));
                f.t = t / tl;
            }
            else
            {
                // Duff, Burgess, Christensen, Hery, Kensler, Liani, Villemin: "Building an orthonormal basis,
                // revisited", JCGT 6(1), 2017: continuous except across n.z = 0's sign switch, branch-free.
                const Eigen::Vector3d &n = f.n;
                const double s = std::copysign(1.0, n.z());
                const double a = -1.0 / (s + n.z());
                const double b = n.x() * n.y() * a;
                f.t = Eigen::Vector3d(1.0 + s * n.x() * n.x() * a, s * b, -s * n.x());
            }
            f.o = f.n.cross(f.t);
            return f;
        }

        /** 6 x (3|4) block of G for one contact, torques divided by L; torsion column maps \a torsionScale
            times the 4th variable (1 / L for physical m_n, 1 for m_n / L). */
        void writeGraspBlock(const detail::ContactFrameData &f, const Eigen::Vector3d &center, double invL,
                             bool soft, double torsionScale, double *col)
        {
            const Eigen::Vector3d r = f.p - center;
            const Eigen::Vector3d *dirs[3] = {&f.n, &f.t, &f.o};
            for (int k = 0; k < 3; ++k)
            {
                const Eigen::Vector3d &d = *dirs[k];
                const Eigen::Vector3d tau = r.cross(d) * invL;
                double *c = col + 6 * k;
                c[0] = d.x();
                c[1] = d.y();
                c[2] = d.z();
                c[3] = tau.x();
                c[4] = tau.y();
                c[5] = tau.z();
            }
            if (soft)
            {
                double *c = col + 18;
                c[0] = c[1] = c[2] = 0.0;
                c[3] = f.n.x() * torsionScale;
                c[4] = f.n.y() * torsionScale;
                c[5] = f.n.z() * torsionScale;
            }
        }
    }  // namespace

    namespace detail
    {
        void prepareContacts(const std::vector<Contact> &contacts, const char *function,
                             std::vector<ContactFrameData> &out)
        {
            out.resize(contacts.size());
            for (std::size_t i = 0; i < contacts.size(); ++i)
                out[i] = makeFrame(contacts[i], function, "contacts", i, true);
        }

        void checkCenter(const Eigen::Vector3d &center, const char *function, const char *field)
        {
            if (!isFinite(center))
                throwError(function, ": ", field, ": must be finite, got ", Vec3Printer{center});
        }

        void checkTorqueScale(double torqueScale, const char *function)
        {
            if (!std::isfinite(torqueScale) || !(torqueScale > 0.0))
                throwError(function, ": torqueScale: must be finite and > 0 (m), got ", torqueScale);
        }

        void checkConeEdges(int coneEdges, const char *function)
        {
            if (coneEdges < 3)
                throwError(function, ": coneEdges: must be >= 3, got ", coneEdges);
        }

        void buildEdgeWrenches(const std::vector<ContactFrameData> &frames, const Eigen::Vector3d &center,
                               double torqueScale, int coneEdges, std::vector<Vector6d> &out)
        {
            out.resize(frames.size() * static_cast<std::size_t>(coneEdges));
            const double invL = 1.0 / torqueScale;
            const double step = 2.0 * M_PI / coneEdges;
            std::size_t idx = 0;
            for (const ContactFrameData &f : frames)
            {
                const Eigen::Vector3d r = f.p - center;
                // (p - c) x f_k = (p - c) x n + mu (cos (p - c) x t + sin (p - c) x o): three cross products
                const Eigen::Vector3d rn = r.cross(f.n) * invL;
                const Eigen::Vector3d rt = r.cross(f.t) * (invL * f.mu);
                const Eigen::Vector3d ro = r.cross(f.o) * (invL * f.mu);
                const Eigen::Vector3d mt = f.t * f.mu;
                const Eigen::Vector3d mo = f.o * f.mu;
                for (int k = 0; k < coneEdges; ++k)
                {
                    const double c = std::cos(step * k);
                    const double s = std::sin(step * k);
                    Vector6d &w = out[idx++];
                    w.head<3>() = f.n + c * mt + s * mo;
                    w.tail<3>() = rn + c * rt + s * ro;
                }
            }
        }

        double maxNorm(const std::vector<Vector6d> &w)
        {
            double m = 0.0;
            for (const Vector6d &v : w)
                m = std::max(m, v.squaredNorm());
            return std::sqrt(m);
        }

        bool selectInitialSimplex(const std::vector<Vector6d> &w, double tolerance, int simplex[7],
                                  std::vector<Vector6d> &scratch)
        {
            const std::size_t n = w.size();
            if (n < 7)
                return false;
            Vector6d mean = Vector6d::Zero();
            for (const Vector6d &v : w)
                mean += v;
            mean /= static_cast<double>(n);
            int best = 0;
            double bestDist = -1.0;
            for (std::size_t i = 0; i < n; ++i)
            {
                const double d = (w[i] - mean).squaredNorm();
                if (d > bestDist)
                {
                    bestDist = d;
                    best = static_cast<int>(i);
                }
            }
            simplex[0] = best;
            // residuals of w_i - w_best after projecting out the chosen directions (modified Gram-Schmidt)
            scratch.resize(n);
            for (std::size_t i = 0; i < n; ++i)
                scratch[i] = w[i] - w[best];
            Eigen::Matrix<double, 6, 6> basis;
            for (int k = 1; k < 7; ++k)
            {
                best = -1;
                bestDist = -1.0;
                for (std::size_t i = 0; i < n; ++i)
                {
                    const double d = scratch[i].squaredNorm();
                    if (d > bestDist)
                    {
                        bestDist = d;
                        best = static_cast<int>(i);
                    }
                }
                if (!(std::sqrt(bestDist) > tolerance))
                    return false;
                simplex[k] = best;
                // reorthogonalise the new direction against the basis once more ("twice is enough")
                Vector6d q = scratch[best];
                for (int j = 0; j < k - 1; ++j)
                    q -= basis.col(j).dot(q) * basis.col(j);
                q.normalize();
                basis.col(k - 1) = q;
                for (std::size_t i = 0; i < n; ++i)
                    scratch[i] -= q.dot(scratch[i]) * q;
            }
            return true;
        }

        void describeContacts(std::ostream &os, const std::vector<Contact> &contacts)
        {
            os << contacts.size() << " contacts:";
            for (std::size_t i = 0; i < contacts.size(); ++i)
            {
                const Contact &c = contacts[i];
                os << " [" << i << "] position " << Vec3Printer{c.position} << " normal " << Vec3Printer{c.normal}
                   << " mu " << c.mu;
                if (c.tangent.squaredNorm() > 0.0)
                    os << " tangent " << Vec3Printer{c.tangent};
                os << ";";
            }
        }

        GraspQualityWorkspace &threadWorkspace()
        {
            thread_local GraspQualityWorkspace workspace;
            return workspace;
        }
    }  // namespace detail

    GraspQualityWorkspace::Impl::Impl() : clp(nullptr, &detail::destroyClp)
    {
        // room for 16 contacts x 8 cone edges and a few thousand facets before any growth
        frames.reserve(16);
        wrenches.reserve(128);
        residuals.reserve(128);
        inHull.reserve(128);
        facets.reserve(4096);
        freeFacets.reserve(4096);
        stack.reserve(4096);
        visibleFacets.reserve(4096);
        horizon.reserve(4096);
        newFacets.reserve(4096);
        keys.resize(4096, detail::RidgeKey{0, 0, 0, 0, false});
    }

    GraspQualityWorkspace::Impl::~Impl() = default;

    GraspQualityWorkspace::GraspQualityWorkspace() : impl_(new Impl)
    {
    }

    GraspQualityWorkspace::~GraspQualityWorkspace() = default;

    std::size_t GraspQualityWorkspace::epsilonFallbackCount() const
    {
        return impl_->epsilonFallbacks;
    }

    Eigen::Matrix3d contactFrame(const Contact &contact)
    {
        const detail::ContactFrameData f = makeFrame(contact, "contactFrame", "contact", 0, false);
        Eigen::Matrix3d r;
        r.col(0) = f.n;
        r.col(1) = f.t;
        r.col(2) = f.o;
        return r;
    }

    Eigen::MatrixXd graspMatrix(const std::vector<Contact> &contacts, const Eigen::Vector3d &center,
                                ContactModel model)
    {
        return graspMatrix(contacts, center, model, 1.0);
    }

    Eigen::MatrixXd graspMatrix(const std::vector<Contact> &contacts, const Eigen::Vector3d &center,
                                ContactModel model, double torqueScale)
    {
        const char *fn = "graspMatrix";
        std::vector<detail::ContactFrameData> frames;
        detail::prepareContacts(contacts, fn, frames);
        detail::checkCenter(center, fn, "center");
        detail::checkTorqueScale(torqueScale, fn);
        const bool soft = model == ContactModel::SoftFinger;
        const int per = soft ? 4 : 3;
        Eigen::MatrixXd g(6, per * static_cast<Eigen::Index>(frames.size()));
        const double invL = 1.0 / torqueScale;
        for (std::size_t i = 0; i < frames.size(); ++i)
            writeGraspBlock(frames[i], center, invL, soft, invL, g.data() + 6 * per * i);
        return g;
    }

    namespace detail
    {
        /** Block writer shared with the LP code (LP variables use m_n / L, so torsionScale = 1). */
        void writeGraspMatrixLp(const std::vector<ContactFrameData> &frames, const Eigen::Vector3d &center,
                                double torqueScale, bool soft, double *out)
        {
            const int per = soft ? 4 : 3;
            const double invL = 1.0 / torqueScale;
            for (std::size_t i = 0; i < frames.size(); ++i)
                writeGraspBlock(frames[i], center, invL, soft, 1.0, out + 6 * per * i);
        }
    }  // namespace detail

    double haradaQuality(const std::vector<Contact> &contacts, const Eigen::Vector3d &center, double torqueScale)
    {
        return haradaQuality(contacts, center, torqueScale, detail::threadWorkspace());
    }

    double haradaQuality(const std::vector<Contact> &contacts, const Eigen::Vector3d &center, double torqueScale,
                         GraspQualityWorkspace &workspace)
    {
        using Matrix6d = Eigen::Matrix<double, 6, 6>;
        const char *fn = "haradaQuality";
        GraspQualityWorkspace::Impl &ws = workspace.impl();
        detail::prepareContacts(contacts, fn, ws.frames);
        detail::checkCenter(center, fn, "center");
        detail::checkTorqueScale(torqueScale, fn);
        const std::size_t nc = ws.frames.size();
        if (nc == 0)
            return 0.0;

        // M = n_c sum_i G_i S_i^-1 G_i^T and w_c = sum_i G_i n_i, with G_i = [I; [r_i]x / L]
        const double invL = 1.0 / torqueScale;
        Matrix6d m = Matrix6d::Zero();
        detail::Vector6d wc = detail::Vector6d::Zero();
        for (const detail::ContactFrameData &f : ws.frames)
        {
            const Eigen::Vector3d r = (f.p - center) * invL;
            const double mu2 = f.mu * f.mu;
            const Eigen::Matrix3d sInv =
                0.5 * ((1.0 - mu2) * f.n * f.n.transpose() + mu2 * Eigen::Matrix3d::Identity());
            Eigen::Matrix3d rx;
            rx << 0.0, -r.z(), r.y(), r.z(), 0.0, -r.x(), -r.y(), r.x(), 0.0;
            Eigen::Matrix<double, 6, 3> gi;
            gi.topRows<3>().setIdentity();
            gi.bottomRows<3>() = rx;
            m.noalias() += gi * sInv * gi.transpose();
            wc.head<3>() += f.n;
            wc.tail<3>() += rx * f.n;
        }
        m *= static_cast<double>(nc);

        Eigen::SelfAdjointEigenSolver<Matrix6d> eig(m);
        const detail::Vector6d lambda = eig.eigenvalues();  // ascending
        const double lmin = lambda(0);
        if (!(lmin > 1e-12 * lambda(5)))
            return 0.0;
        // origin relative to the ellipsoid centre, in principal axes
        const detail::Vector6d y = -(eig.eigenvectors().transpose() * wc);
        double mahalanobis2 = 0.0;
        for (int k = 0; k < 6; ++k)
            mahalanobis2 += y(k) * y(k) / lambda(k);
        if (!(mahalanobis2 < 1.0 - 1e-12))
            return 0.0;

        // Closest surface point x(nu)_k = lambda_k y_k / (lambda_k + nu) with nu in [-lambda_min, 0] solving
        // F(nu) = sum_k lambda_k y_k^2 / (lambda_k + nu)^2 = 1 (F decreasing, F(0) < 1).
        auto contributions = [&](double nu, detail::Vector6d &fk) {
            double sum = 0.0;
            for (int k = 0; k < 6; ++k)
            {
                const double den = lambda(k) + nu;
                if (den <= 0.0)
                {
                    if (y(k) != 0.0)
                        return std::numeric_limits<double>::infinity();
                    fk(k) = 0.0;
                    continue;
                }
                fk(k) = lambda(k) * y(k) * y(k) / (den * den);
                sum += fk(k);
            }
            return sum;
        };
        detail::Vector6d fk;
        double lo = -lmin;
        double hi = 0.0;
        double nu = lo;
        if (contributions(lo, fk) > 1.0)
        {
            for (int iter = 0; iter < 200; ++iter)
            {
                const double mid = 0.5 * (lo + hi);
                if (mid <= lo || mid >= hi)
                    break;
                if (contributions(mid, fk) > 1.0)
                    lo = mid;
                else
                    hi = mid;
            }
            nu = hi;
        }
        const double sum = contributions(nu, fk);
        // |x - y|^2 = nu^2 sum_k F_k / lambda_k; the constraint residual 1 - sum belongs to the axis nearest
        // the pole (lambda_min), which also covers the case where y has no component along it.
        double dist2 = 0.0;
        for (int k = 0; k < 6; ++k)
            dist2 += fk(k) / lambda(k);
        dist2 += (1.0 - sum) / lmin;
        dist2 *= nu * nu;
        return std::sqrt(std::max(0.0, dist2));
    }
}  // namespace ompl_grasp
