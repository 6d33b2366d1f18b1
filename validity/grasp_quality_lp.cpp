/* ompl_grasp: the seed's force-closure test (rank of G, LP2, LP3): fast exact path with Clp as reference/fallback. */
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <sstream>

#include <ClpSimplex.hpp>
#include <ClpPrimalColumnDantzig.hpp>
#include <CoinError.hpp>
#include <CoinFinite.hpp>
#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/validity/detail/grasp_quality_detail.h"
#include "ompl_grasp/validity/grasp_quality.h"

static_assert(sizeof(CoinBigIndex) == sizeof(int), "the LP arrays assume CoinBigIndex == int");

namespace ompl_grasp
{
    namespace detail
    {
        void destroyClp(ClpSimplex *clp)
        {
            delete clp;
        }
    }  // namespace detail

    namespace
    {
        const char *const kFn = "checkForceClosure";

        const char *modelName(ContactModel model)
        {
            return model == ContactModel::SoftFinger ? "SoftFinger" : "PointWithFriction";
        }

        void validateOptions(const ForceClosureOptions &o, std::size_t contactCount)
        {
            if (o.model != ContactModel::SoftFinger && o.model != ContactModel::PointWithFriction)
                throwError(kFn, ": options.model: unknown contact model ", static_cast<int>(o.model));
            if (o.pyramidSides < 3)
                throwError(kFn, ": options.pyramidSides: must be >= 3, got ", o.pyramidSides);
            if (!std::isfinite(o.torsionalFriction) || o.torsionalFriction < 0.0)
                throwError(kFn, ": options.torsionalFriction: must be finite and >= 0, got ", o.torsionalFriction);
            if (o.model == ContactModel::SoftFinger && !(o.torsionalFriction > 0.0))
                throwError(kFn, ": options.torsionalFriction: must be > 0 for ContactModel::SoftFinger (use "
                                "ContactModel::PointWithFriction for contacts without torsional friction), got ",
                           o.torsionalFriction);
            detail::checkCenter(o.center, kFn, "options.center");
            if (!std::isfinite(o.torqueScale) || o.torqueScale < 0.0)
                throwError(kFn, ": options.torqueScale: must be finite and >= 0 (m; 0 = automatic), got ",
                           o.torqueScale);
            if (!std::isfinite(o.rankTolerance) || o.rankTolerance < 0.0)
                throwError(kFn, ": options.rankTolerance: must be finite and >= 0, got ", o.rankTolerance);
            if (!std::isfinite(o.marginTolerance) || o.marginTolerance < 0.0)
                throwError(kFn, ": options.marginTolerance: must be finite and >= 0, got ", o.marginTolerance);
            if (o.lpIterationLimit < 0)
                throwError(kFn, ": options.lpIterationLimit: must be >= 0, got ", o.lpIterationLimit);
            if (o.handJacobian != nullptr)
            {
                const Eigen::MatrixXd &j = *o.handJacobian;
                const int per = o.model == ContactModel::SoftFinger ? 4 : 3;
                const Eigen::Index expected = per * static_cast<Eigen::Index>(contactCount);
                if (j.rows() != expected)
                    throwError(kFn, ": options.handJacobian: expected ", expected, " rows (", per,
                               " per contact for ContactModel::", modelName(o.model), ", ", contactCount,
                               " contacts), got ", j.rows());
                for (Eigen::Index c = 0; c < j.cols(); ++c)
                    for (Eigen::Index r = 0; r < j.rows(); ++r)
                        if (!std::isfinite(j(r, c)))
                            throwError(kFn, ": options.handJacobian(", r, ", ", c, "): must be finite, got ",
                                       j(r, c));
            }
        }

        using Matrix6d = Eigen::Matrix<double, 6, 6>;

        /** Number of singular values of \a r above \a tolerance times the largest (Jacobi SVD). */
        int rankFromSvd(const Matrix6d &r, double tolerance)
        {
            const Eigen::Matrix<double, 6, 1> sigma = Eigen::JacobiSVD<Matrix6d>(r).singularValues();
            int rank = 0;
            for (int k = 0; k < 6; ++k)
                rank += sigma(k) > tolerance * sigma(0) ? 1 : 0;
            return rank;
        }

        /** rank(G) of the 6 x m matrix \a g (column-major): the number of singular values above \a tolerance times
            the largest. Householder QR of G^T (copied into \a scratch) gives a 6 x 6 triangular R with the singular
            values of G. Full rank is then certified cheaply when 1 / |R^-1|_F > tolerance |R|_F (the left side is a
            lower bound of sigma_min, |R|_F an upper bound of sigma_max); otherwise (rank-deficient or nearly so) the
            singular values come from a Jacobi SVD of R. Allocation-free once \a scratch has grown. */
        int graspRank(const double *g, int m, double tolerance, std::vector<double> &scratch)
        {
            if (m < 6)
            {
                // fewer columns than rows: the SVD of G padded with zero columns to 6 x 6
                Matrix6d r = Matrix6d::Zero();
                for (int j = 0; j < m; ++j)
                    for (int k = 0; k < 6; ++k)
                        r(k, j) = g[6 * j + k];
                return rankFromSvd(r, tolerance);
            }
            // a = G^T, row-major m x 6 (exactly the layout of g)
            if (scratch.size() < 6 * static_cast<std::size_t>(m))
                scratch.resize(6 * static_cast<std::size_t>(m));
            double *a = scratch.data();
            std::copy(g, g + 6 * static_cast<std::ptrdiff_t>(m), a);
            Matrix6d r = Matrix6d::Zero();
            for (int k = 0; k < 6; ++k)
            {
                double norm2 = 0.0;
                for (int j = k; j < m; ++j)
                    norm2 += a[6 * j + k] * a[6 * j + k];
                const double alpha = std::sqrt(norm2);
                if (alpha > 0.0)  // else the column is already zero below row k: R(k, k) = 0, no reflection
                {
                    const double x0 = a[6 * k + k];
                    const double sign = x0 >= 0.0 ? 1.0 : -1.0;
                    a[6 * k + k] = x0 + sign * alpha;  // reflector v in rows k..m-1 of column k
                    const double beta = 1.0 / (alpha * (alpha + std::abs(x0)));
                    for (int c = k + 1; c < 6; ++c)
                    {
                        double s = 0.0;
                        for (int j = k; j < m; ++j)
                            s += a[6 * j + k] * a[6 * j + c];
                        s *= beta;
                        for (int j = k; j < m; ++j)
                            a[6 * j + c] -= s * a[6 * j + k];
                    }
                    r(k, k) = -sign * alpha;
                }
                for (int c = k + 1; c < 6; ++c)
                    r(k, c) = a[6 * k + c];
            }
            // full-rank certificate: X = R^-1 by back substitution
            bool invertible = true;
            for (int k = 0; k < 6; ++k)
                invertible = invertible && r(k, k) != 0.0;
            if (invertible)
            {
                Matrix6d x = Matrix6d::Zero();
                for (int c = 0; c < 6; ++c)
                    for (int i = c; i >= 0; --i)
                    {
                        double s = i == c ? 1.0 : 0.0;
                        for (int l = i + 1; l <= c; ++l)
                            s -= r(i, l) * x(l, c);
                        x(i, c) = s / r(i, i);
                    }
                const double inverseNorm = x.norm();
                if (std::isfinite(inverseNorm) && 1.0 / inverseNorm > tolerance * r.norm())
                    return 6;
            }
            return rankFromSvd(r, tolerance);
        }

        /** Column-ordered LP assembled in the workspace arrays. */
        class LpBuilder
        {
        public:
            explicit LpBuilder(GraspQualityWorkspace::Impl &ws) : ws_(ws)
            {
                ws_.colStart.clear();
                ws_.rowIndex.clear();
                ws_.values.clear();
                ws_.colLower.clear();
                ws_.colUpper.clear();
                ws_.objective.clear();
                ws_.rowLower.clear();
                ws_.rowUpper.clear();
            }

            void beginColumn(double lower, double upper, double cost)
            {
                ws_.colStart.push_back(static_cast<int>(ws_.rowIndex.size()));
                ws_.colLower.push_back(lower);
                ws_.colUpper.push_back(upper);
                ws_.objective.push_back(cost);
            }

            void add(int row, double value)
            {
                if (value != 0.0)
                {
                    ws_.rowIndex.push_back(row);
                    ws_.values.push_back(value);
                }
            }

            void addRow(double lower, double upper)
            {
                ws_.rowLower.push_back(lower);
                ws_.rowUpper.push_back(upper);
            }

            /** Solve (minimise), return the last column's value; throws on anything but an optimum. */
            double solve(const char *lpName, int iterationLimit, const std::vector<Contact> &contacts,
                         const ForceClosureOptions &options, double torqueScale)
            {
                ws_.colStart.push_back(static_cast<int>(ws_.rowIndex.size()));
                const int cols = static_cast<int>(ws_.colLower.size());
                const int rows = static_cast<int>(ws_.rowLower.size());
                // No persistent arrays (setPersistenceFlag / startFinishOptions): Clp 1.17 can shrink them inside
                // primal() (when it switches to its dual simplex, ClpSimplexDual::statusOfProblemInDual) and a
                // later, larger model then overruns them in ClpSimplex::createRim (found by valgrind on random
                // grasps). So each solve re-creates Clp's work arrays; the model object itself is reused.
                if (!ws_.clp)
                {
                    ws_.clp.reset(new ClpSimplex);
                    // Dantzig pricing: about 10% fewer instructions than steepest edge on these small LPs
                    ClpPrimalColumnDantzig pricing;
                    ws_.clp->setPrimalColumnPivotAlgorithm(pricing);
                }
                ClpSimplex &clp = *ws_.clp;
                int status = -1;
                int secondary = 0;
                std::string coinMessage;
                try
                {
                    clp.setLogLevel(0);
                    clp.loadProblem(cols, rows, ws_.colStart.data(), ws_.rowIndex.data(), ws_.values.data(),
                                    ws_.colLower.data(), ws_.colUpper.data(), ws_.objective.data(),
                                    ws_.rowLower.data(), ws_.rowUpper.data());
                    clp.setLogLevel(0);
                    clp.scaling(0);
                    clp.setMaximumIterations(iterationLimit);
                    clp.primal(0);
                    status = clp.status();
                    secondary = clp.secondaryStatus();
                }
                catch (const CoinError &e)
                {
                    coinMessage = e.className() + "::" + e.methodName() + ": " + e.message();
                }
                if (status != 0)
                {
                    // start the next solve from a fresh model (nothing of a stopped or failed solve is kept)
                    ws_.clp.reset();
                    std::ostringstream os;
                    os.precision(17);
                    os << kFn << ": Clp did not solve " << lpName << " (status " << status << ", secondary status "
                       << secondary;
                    if (status == 3)
                        os << ", iteration limit " << iterationLimit;
                    if (!coinMessage.empty())
                        os << ", " << coinMessage;
                    os << ") with model " << modelName(options.model) << ", pyramidSides " << options.pyramidSides
                       << ", torsionalFriction " << options.torsionalFriction << ", torqueScale " << torqueScale
                       << ", center (" << options.center.x() << ", " << options.center.y() << ", "
                       << options.center.z() << "); ";
                    detail::describeContacts(os, contacts);
                    throw Error(os.str());
                }
                return std::max(0.0, clp.primalColumnSolution()[cols - 1]);
            }

        private:
            GraspQualityWorkspace::Impl &ws_;
        };

        /** Unit inward face normals of contact \a f's linearised cone in LP variables, row-major into \a out
            (faces x per); returns the face count. */
        int writeFaceRows(const detail::ContactFrameData &f, int sides, bool soft, double bv, double *out)
        {
            const double r = f.mu * std::cos(M_PI / sides);
            const int per = soft ? 4 : 3;
            int face = 0;
            for (int k = 0; k < sides; ++k)
            {
                const double phi = (2.0 * k + 1.0) * M_PI / sides;
                const double c = std::cos(phi);
                const double s = std::sin(phi);
                if (!soft)
                {
                    const double inv = 1.0 / std::sqrt(r * r + 1.0);
                    double *a = out + per * face++;
                    a[0] = r * inv;
                    a[1] = -c * inv;
                    a[2] = -s * inv;
                    continue;
                }
                const double inv = 1.0 / std::sqrt(r * r * bv * bv + bv * bv + r * r);
                for (int sign = 1; sign >= -1; sign -= 2)
                {
                    double *a = out + per * face++;
                    a[0] = r * bv * inv;
                    a[1] = -bv * c * inv;
                    a[2] = -bv * s * inv;
                    a[3] = -sign * r * inv;
                }
            }
            return face;
        }
    }  // namespace

    namespace
    {
        /** LP2 with Clp (variables lambda (free), d >= 0; rows G lambda = 0, F lambda - d >= 0, e lambda <= n_c). */
        double solveLp2Clp(GraspQualityWorkspace::Impl &ws, const std::vector<Contact> &contacts,
                           const ForceClosureOptions &options, int per, int faces, double torqueScale)
        {
            const double inf = COIN_DBL_MAX;
            const int nc = static_cast<int>(ws.frames.size());
            const int m = per * nc;
            const bool soft = per == 4;
            ws.faceRows.resize(static_cast<std::size_t>(faces) * per * nc);
            for (int i = 0; i < nc; ++i)
                writeFaceRows(ws.frames[i], options.pyramidSides, soft, options.torsionalFriction,
                              ws.faceRows.data() + static_cast<std::size_t>(faces) * per * i);
            LpBuilder lp(ws);
            const int eRow = 6 + faces * nc;
            for (int j = 0; j < m; ++j)
            {
                const int i = j / per;
                const int comp = j % per;
                lp.beginColumn(-inf, inf, 0.0);
                for (int r = 0; r < 6; ++r)
                    lp.add(r, ws.gLp[6 * j + r]);
                const double *a = ws.faceRows.data() + static_cast<std::size_t>(faces) * per * i;
                for (int f = 0; f < faces; ++f)
                    lp.add(6 + faces * i + f, a[per * f + comp]);
                if (comp == 0)
                    lp.add(eRow, 1.0);
            }
            lp.beginColumn(0.0, inf, -1.0);
            for (int f = 0; f < faces * nc; ++f)
                lp.add(6 + f, -1.0);
            for (int r = 0; r < 6; ++r)
                lp.addRow(0.0, 0.0);
            for (int f = 0; f < faces * nc; ++f)
                lp.addRow(0.0, inf);
            lp.addRow(-inf, static_cast<double>(nc));
            return lp.solve("LP2", options.lpIterationLimit, contacts, options, torqueScale);
        }

        /** LP3 with Clp (rows G lambda = 0, J^T lambda = 0, f_n,i - d >= 0, e lambda <= n_c); ws.jacobianLp holds
            J in LP variables. */
        double solveLp3Clp(GraspQualityWorkspace::Impl &ws, const std::vector<Contact> &contacts,
                           const ForceClosureOptions &options, int per, int nq, double torqueScale)
        {
            const double inf = COIN_DBL_MAX;
            const int nc = static_cast<int>(ws.frames.size());
            const int m = per * nc;
            LpBuilder lp(ws);
            const int normalRow = 6 + nq;
            const int eRow = normalRow + nc;
            for (int j = 0; j < m; ++j)
            {
                const int i = j / per;
                const int comp = j % per;
                lp.beginColumn(-inf, inf, 0.0);
                for (int r = 0; r < 6; ++r)
                    lp.add(r, ws.gLp[6 * j + r]);
                for (int q = 0; q < nq; ++q)
                    lp.add(6 + q, ws.jacobianLp[static_cast<std::size_t>(q) * m + j]);
                if (comp == 0)
                {
                    lp.add(normalRow + i, 1.0);
                    lp.add(eRow, 1.0);
                }
            }
            lp.beginColumn(0.0, inf, -1.0);
            for (int i = 0; i < nc; ++i)
                lp.add(normalRow + i, -1.0);
            for (int r = 0; r < 6 + nq; ++r)
                lp.addRow(0.0, 0.0);
            for (int i = 0; i < nc; ++i)
                lp.addRow(0.0, inf);
            lp.addRow(-inf, static_cast<double>(nc));
            return lp.solve("LP3", options.lpIterationLimit, contacts, options, torqueScale);
        }

        /** Book-keeping of one fast solve: true (and \a margin set) when it succeeded, else one more fallback. */
        bool record(GraspQualityWorkspace::Impl &ws, const detail::MarginLpResult &r, double &margin)
        {
            if (r.status != detail::MarginLpStatus::Solved)
            {
                ++ws.lpFallbacks;
                ws.lastLpTrouble = r.trouble;
                return false;
            }
            ++ws.fastLpSolves;
            ws.fastLpPivots += static_cast<std::size_t>(r.iterations);
            margin = r.margin;
            return true;
        }

        /** The fast LP2's data: per contact the cone generators s_ik (n_g pyramid edges, then for soft fingers the
            2 torsional generators; rows of 3 or 4 LP variables) and the axis margin a_i, the common first component
            of the unit face normals of writeFaceRows(). Returns the generators per contact. */
        int writeGenerators(GraspQualityWorkspace::Impl &ws, const ForceClosureOptions &options, bool soft)
        {
            const int sides = options.pyramidSides;
            const int per = soft ? 4 : 3;
            const int gens = soft ? sides + 2 : sides;
            const int nc = static_cast<int>(ws.frames.size());
            const double bv = options.torsionalFriction;
            ws.pyramidTrig.resize(2 * static_cast<std::size_t>(sides));
            for (int k = 0; k < sides; ++k)
            {
                const double angle = 2.0 * M_PI * k / sides;
                ws.pyramidTrig[2 * k] = std::cos(angle);
                ws.pyramidTrig[2 * k + 1] = std::sin(angle);
            }
            ws.generatorRows.resize(static_cast<std::size_t>(gens) * per * nc);
            ws.axisMargins.resize(static_cast<std::size_t>(nc));
            const double halfAngle = std::cos(M_PI / sides);
            for (int i = 0; i < nc; ++i)
            {
                const double mu = ws.frames[i].mu;
                double *out = ws.generatorRows.data() + static_cast<std::size_t>(gens) * per * i;
                for (int k = 0; k < sides; ++k, out += per)
                {
                    out[0] = 1.0;
                    out[1] = mu * ws.pyramidTrig[2 * k];
                    out[2] = mu * ws.pyramidTrig[2 * k + 1];
                    if (soft)
                        out[3] = 0.0;
                }
                if (soft)
                    for (int sign = 1; sign >= -1; sign -= 2, out += per)
                    {
                        out[0] = 1.0;
                        out[1] = out[2] = 0.0;
                        out[3] = sign * bv;
                    }
                const double r = mu * halfAngle;
                ws.axisMargins[i] = soft ? r * bv * (1.0 / std::sqrt(r * r * bv * bv + bv * bv + r * r))
                                         : r * (1.0 / std::sqrt(r * r + 1.0));
            }
            return gens;
        }

        ForceClosureResult run(const std::vector<Contact> &contacts, const ForceClosureOptions &options,
                               GraspQualityWorkspace &workspace, bool fast)
        {
            GraspQualityWorkspace::Impl &ws = workspace.impl();
            detail::prepareContacts(contacts, kFn, ws.frames);
            validateOptions(options, contacts.size());

            ForceClosureResult result;
            const int nc = static_cast<int>(ws.frames.size());
            if (nc == 0)
                return result;
            const bool soft = options.model == ContactModel::SoftFinger;
            const int per = soft ? 4 : 3;
            const int m = per * nc;

            double torqueScale = options.torqueScale;
            if (torqueScale == 0.0)
            {
                for (const detail::ContactFrameData &f : ws.frames)
                    torqueScale = std::max(torqueScale, (f.p - options.center).norm());
                if (!(torqueScale > 1e-9))
                    torqueScale = 1.0;
            }

            // Step 1: rank(G)
            ws.gLp.resize(6 * static_cast<std::size_t>(m));
            detail::writeGraspMatrixLp(ws.frames, options.center, torqueScale, soft, ws.gLp.data());
            result.rankG = graspRank(ws.gLp.data(), m, options.rankTolerance, ws.rankScratch);
            if (result.rankG < 6)
                return result;

            // Step 2: LP2
            const int faces = soft ? 2 * options.pyramidSides : options.pyramidSides;
            bool solved = false;
            if (fast)
            {
                const int gens = writeGenerators(ws, options, soft);
                detail::FormClosureLp lp;
                lp.contacts = nc;
                lp.perContact = per;
                lp.g = ws.gLp.data();
                lp.generators = ws.generatorRows.data();
                lp.generatorsPerContact = gens;
                lp.axisMargin = ws.axisMargins.data();
                lp.iterationLimit = options.lpIterationLimit;
                solved = record(ws, detail::solveFormClosureLp(lp, ws.fastLp), result.formClosureMargin);
            }
            if (!solved)
                result.formClosureMargin = solveLp2Clp(ws, contacts, options, per, faces, torqueScale);
            result.frictionalFormClosure = result.formClosureMargin > options.marginTolerance;
            if (!result.frictionalFormClosure || options.handJacobian == nullptr)
            {
                result.forceClosure = result.frictionalFormClosure;
                return result;
            }

            // Step 3: LP3. The LP variables carry m_n / L, so the torsion rows of J are multiplied by L.
            const Eigen::MatrixXd &jac = *options.handJacobian;
            const int nq = static_cast<int>(jac.cols());
            ws.jacobianLp.resize(static_cast<std::size_t>(m) * nq);
            for (int q = 0; q < nq; ++q)
                for (int j = 0; j < m; ++j)
                    ws.jacobianLp[static_cast<std::size_t>(q) * m + j] = jac(j, q) * (j % per == 3 ? torqueScale : 1.0);
            solved = false;
            if (fast)
            {
                // F = e_1 per contact: the rows f_n,i - d >= 0
                ws.faceRows.assign(static_cast<std::size_t>(per) * nc, 0.0);
                for (int i = 0; i < nc; ++i)
                    ws.faceRows[static_cast<std::size_t>(per) * i] = 1.0;
                detail::MarginLp lp;
                lp.contacts = nc;
                lp.perContact = per;
                lp.g = ws.gLp.data();
                lp.extra = ws.jacobianLp.data();
                lp.extraColumns = nq;
                lp.faceRows = ws.faceRows.data();
                lp.faces = 1;
                lp.iterationLimit = options.lpIterationLimit;
                solved = record(ws, detail::solveMarginLp(lp, ws.fastLp), result.internalForceMargin);
            }
            if (!solved)
                result.internalForceMargin = solveLp3Clp(ws, contacts, options, per, nq, torqueScale);
            result.forceClosure = !(result.internalForceMargin > options.marginTolerance);
            return result;
        }
    }  // namespace

    std::size_t GraspQualityWorkspace::forceClosureFallbackCount() const
    {
        return impl_->lpFallbacks;
    }

    std::size_t GraspQualityWorkspace::forceClosureFastSolveCount() const
    {
        return impl_->fastLpSolves;
    }

    ForceClosureResult checkForceClosure(const std::vector<Contact> &contacts, const ForceClosureOptions &options)
    {
        return run(contacts, options, detail::threadWorkspace(), true);
    }

    ForceClosureResult checkForceClosure(const std::vector<Contact> &contacts, const ForceClosureOptions &options,
                                         GraspQualityWorkspace &workspace)
    {
        return run(contacts, options, workspace, true);
    }

    ForceClosureResult checkForceClosureClp(const std::vector<Contact> &contacts, const ForceClosureOptions &options)
    {
        return run(contacts, options, detail::threadWorkspace(), false);
    }

    ForceClosureResult checkForceClosureClp(const std::vector<Contact> &contacts, const ForceClosureOptions &options,
                                            GraspQualityWorkspace &workspace)
    {
        return run(contacts, options, workspace, false);
    }
    namespace
    {
        const char *const kSqueeze = "squeezeBalance";

        void checkSqueezeOptions(const SqueezeBalanceOptions &o)
        {
            auto finitePositive = [](double v) { return std::isfinite(v) && v > 0.0; };
            if (!finitePositive(o.objectMass))
                throwError(kSqueeze, ": options.objectMass: must be finite and > 0 (kg), got ", o.objectMass);
            if (!finitePositive(o.gravity))
                throwError(kSqueeze, ": options.gravity: must be finite and > 0 (m/s^2), got ", o.gravity);
            if (!std::isfinite(o.acceleration) || o.acceleration < 0.0 || o.acceleration >= o.gravity)
                throwError(kSqueeze, ": options.acceleration: must be in [0, gravity) (m/s^2), got ", o.acceleration);
            if (!o.up.allFinite() || o.up.norm() < 1e-9)
                throwError(kSqueeze, ": options.up: must be a finite non-zero vector");
            detail::checkCenter(o.center, kSqueeze, "options.center");
            if (!finitePositive(o.fingerForce))
                throwError(kSqueeze, ": options.fingerForce: must be finite and > 0 (N), got ", o.fingerForce);
            if (!std::isfinite(o.forceRatio) || o.forceRatio < 1.0)
                throwError(kSqueeze, ": options.forceRatio: must be finite and >= 1, got ", o.forceRatio);
            if (!std::isfinite(o.frictionSafetyFactor) || o.frictionSafetyFactor < 1.0)
                throwError(kSqueeze, ": options.frictionSafetyFactor: must be finite and >= 1, got ",
                           o.frictionSafetyFactor);
        }

        /** Scratch of one squeezeBalance() LP (per thread, reused). */
        struct SqueezeScratch
        {
            std::vector<detail::ContactFrameData> frames;
            std::vector<int> colStart, rowIndex;
            std::vector<double> values, colLower, colUpper, objective, rowLower, rowUpper;
            std::unique_ptr<ClpSimplex> clp;
            detail::FastLpScratch fast;
        };

        // Fast path of squeezeBalance() (up to kFastSqueezeContacts contacts, the pinches it is used for). The
        // forces are x_i = (f_n, f_t, f_o) per contact in its frame; the 4-edge pyramid t+ + t- + o+ + o- <= mu f_n
        // of the Clp formulation is the same set as |f_t| + |f_o| <= mu f_n, i.e. the four rows
        // +-f_t +-f_o - mu f_n <= 0. The six equilibrium rows W x = L (up, 0) are eliminated with an SVD of W^T:
        // x = L x1 + N z (x1 the least-norm solution for L = 1, N an orthonormal basis of W's null space). Phase 1
        // of the remaining inequalities g_j^T x <= h_j (rows scaled to unit length) is the LP
        //     max -s  s.t.  g_j^T N z - s <= h_j - L g_j^T x1,  -s <= 0,  (z, s) free,
        // started at z = 0, s = the largest violation, and solved by the dense simplex of the force-closure fast path
        // (detail::solveDenseLp, certified). s* is the smallest achievable worst violation (N): the load is held when
        // s* <= kSqueezeHeld, not held when s* >= kSqueezeDropped (or when the equilibrium rows have no solution at
        // all); anything in between, and any solver trouble, is left to Clp.
        constexpr int kFastSqueezeContacts = 4;
        constexpr double kSqueezeHeld = 1e-7;      // N, of the order of Clp's primal feasibility tolerance
        constexpr double kSqueezeDropped = 1e-6;   // N
        constexpr double kEquilibriumResidual = 1e-9;  // |W x1 - (up, 0)| of a solvable equilibrium (unit load)

        enum class SqueezeVerdict
        {
            Held,
            Dropped,
            Undecided
        };

        SqueezeVerdict fastSqueeze(SqueezeScratch &ws, const std::vector<char> &active,
                                   const SqueezeBalanceOptions &options, const Eigen::Vector3d &up,
                                   const double (&loads)[2])
        {
            using WtMatrix = Eigen::Matrix<double, Eigen::Dynamic, 6, 0, 3 * kFastSqueezeContacts, 6>;
            const int nc = static_cast<int>(ws.frames.size());
            const int m = 3 * nc;
            WtMatrix wt(m, 6);  // W^T: row 3i + k is the wrench of force direction k (n, t, o) of contact i
            for (int i = 0; i < nc; ++i)
            {
                const detail::ContactFrameData &c = ws.frames[static_cast<std::size_t>(i)];
                const Eigen::Vector3d r = c.p - options.center;
                const Eigen::Vector3d dirs[3] = {c.n, c.t, c.o};
                for (int k = 0; k < 3; ++k)
                {
                    wt.block<1, 3>(3 * i + k, 0) = dirs[k].transpose();
                    wt.block<1, 3>(3 * i + k, 3) = r.cross(dirs[k]).transpose();
                }
            }
            const Eigen::JacobiSVD<WtMatrix> svd(wt, Eigen::ComputeFullU | Eigen::ComputeFullV);
            const auto &sv = svd.singularValues();
            int rank = 0;
            while (rank < sv.size() && sv[rank] > 1e-10 * std::max(1.0, sv[0]))
                ++rank;
            // W = V S U^T: least-norm x1 = U_r S_r^-1 V_r^T (up, 0)
            Eigen::Matrix<double, 6, 1> w1;
            w1 << up, Eigen::Vector3d::Zero();
            Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3 * kFastSqueezeContacts, 1> x1 =
                Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3 * kFastSqueezeContacts, 1>::Zero(m);
            for (int k = 0; k < rank; ++k)
                x1 += svd.matrixU().col(k) * (svd.matrixV().col(k).dot(w1) / sv[k]);
            const double residual = (wt.transpose() * x1 - w1).norm();
            if (!(residual <= kEquilibriumResidual))
                return residual > 1e3 * kEquilibriumResidual ? SqueezeVerdict::Dropped : SqueezeVerdict::Undecided;
            const int p = m - rank;  // dim of the null space

            // inequality rows g^T x_i <= h per contact (g in the contact's (n, t, o) coordinates, unit length)
            int rows = 0;
            for (int i = 0; i < nc; ++i)
                rows += 4 + (active[static_cast<std::size_t>(i)] ? 2 : 1);
            const int lpRows = rows + 1, vars = p + 1;
            detail::FastLpScratch &f = ws.fast;
            f.lpA.resize(static_cast<std::size_t>(lpRows) * vars);
            f.lpB.resize(static_cast<std::size_t>(lpRows));
            f.lpC.assign(static_cast<std::size_t>(vars), 0.0);
            f.lpC[static_cast<std::size_t>(p)] = -1.0;
            f.lpX.resize(static_cast<std::size_t>(vars));
            // the rows (g^T N_i, -1) do not depend on the load; their right-hand side h - L g^T x1_i does:
            // rowH = h / |g|, rowX = g^T x1_i / |g|
            std::array<double, 6 * kFastSqueezeContacts> rowH{}, rowX{};
            int j = 0;
            auto addRow = [&](int i, const Eigen::Vector3d &g, double h) {
                const double norm = g.norm();
                const Eigen::Vector3d gu = g / norm;
                for (int k = 0; k < p; ++k)
                    f.lpA[static_cast<std::size_t>(j) + static_cast<std::size_t>(k) * lpRows] =
                        gu.dot(svd.matrixU().col(rank + k).segment<3>(3 * i));
                f.lpA[static_cast<std::size_t>(j) + static_cast<std::size_t>(p) * lpRows] = -1.0;
                rowH[static_cast<std::size_t>(j)] = h / norm;
                rowX[static_cast<std::size_t>(j)] = gu.dot(x1.segment<3>(3 * i));
                ++j;
            };
            for (int i = 0; i < nc; ++i)
            {
                const double mu = ws.frames[static_cast<std::size_t>(i)].mu / options.frictionSafetyFactor;
                for (int a = -1; a <= 1; a += 2)
                    for (int b = -1; b <= 1; b += 2)
                        addRow(i, Eigen::Vector3d(-mu, a, b), 0.0);
                if (active[static_cast<std::size_t>(i)])
                {
                    addRow(i, -Eigen::Vector3d::UnitX(), -options.fingerForce);
                    addRow(i, Eigen::Vector3d::UnitX(), options.fingerForce * options.forceRatio);
                }
                else
                    addRow(i, -Eigen::Vector3d::UnitX(), 0.0);
            }
            // the last row: -s <= 0
            for (int k = 0; k < p; ++k)
                f.lpA[static_cast<std::size_t>(rows) + static_cast<std::size_t>(k) * lpRows] = 0.0;
            f.lpA[static_cast<std::size_t>(rows) + static_cast<std::size_t>(p) * lpRows] = -1.0;
            f.lpB[static_cast<std::size_t>(rows)] = 0.0;
            for (double load : loads)
            {
                double worst = 0.0;
                for (int r = 0; r < rows; ++r)
                {
                    const double b = rowH[static_cast<std::size_t>(r)] - load * rowX[static_cast<std::size_t>(r)];
                    f.lpB[static_cast<std::size_t>(r)] = b;
                    worst = std::max(worst, -b);
                }
                double sStar = worst;  // no free forces (p == 0): the violation of the only equilibrium solution
                if (p > 0)
                {
                    std::fill(f.lpX.begin(), f.lpX.end(), 0.0);
                    f.lpX[static_cast<std::size_t>(p)] = worst;
                    detail::MarginLpResult result;
                    double violation = 0.0;
                    if (!detail::solveDenseLp(vars, lpRows, 500, f, result, violation))
                        return SqueezeVerdict::Undecided;
                    sStar = f.lpX[static_cast<std::size_t>(p)];
                }
                if (sStar >= kSqueezeDropped)
                    return SqueezeVerdict::Dropped;
                if (!(sStar <= kSqueezeHeld))
                    return SqueezeVerdict::Undecided;
            }
            return SqueezeVerdict::Held;
        }

        bool squeezeBalanceImpl(const std::vector<Contact> &contacts, const std::vector<char> &active,
                                const SqueezeBalanceOptions &options, bool fast)
        {
            checkSqueezeOptions(options);
            if (active.size() != contacts.size())
                throwError(kSqueeze, ": active has ", active.size(), " entries for ", contacts.size(), " contacts");
            thread_local SqueezeScratch ws;
            detail::prepareContacts(contacts, kSqueeze, ws.frames);
            const int nc = static_cast<int>(ws.frames.size());
            if (nc == 0)
                return false;
            const Eigen::Vector3d up = options.up.normalized();
            const double loads[2] = {options.objectMass * (options.gravity + options.acceleration),
                                     options.objectMass * (options.gravity - options.acceleration)};
            if (fast && nc <= kFastSqueezeContacts)
            {
                const SqueezeVerdict v = fastSqueeze(ws, active, options, up, loads);
                if (v != SqueezeVerdict::Undecided)
                    return v == SqueezeVerdict::Held;
            }
            // columns per contact: f_n, f_t+, f_t-, f_o+, f_o-; rows: 6 equilibrium rows, then one pyramid row per contact
            const int cols = 5 * nc, rows = 6 + nc;
            ws.colStart.clear();
            ws.rowIndex.clear();
            ws.values.clear();
            ws.colLower.assign(static_cast<std::size_t>(cols), 0.0);
            ws.colUpper.assign(static_cast<std::size_t>(cols), COIN_DBL_MAX);
            ws.objective.assign(static_cast<std::size_t>(cols), 0.0);
            ws.rowLower.assign(static_cast<std::size_t>(rows), 0.0);
            ws.rowUpper.assign(static_cast<std::size_t>(rows), 0.0);
            for (int i = 0; i < nc; ++i)
            {
                const detail::ContactFrameData &c = ws.frames[static_cast<std::size_t>(i)];
                const double mu = c.mu / options.frictionSafetyFactor;
                const Eigen::Vector3d r = c.p - options.center;
                const Eigen::Vector3d dirs[5] = {c.n, c.t, -c.t, c.o, -c.o};
                for (int k = 0; k < 5; ++k)
                {
                    ws.colStart.push_back(static_cast<int>(ws.rowIndex.size()));
                    const Eigen::Vector3d f = dirs[k];
                    const Eigen::Vector3d m = r.cross(f);
                    for (int j = 0; j < 3; ++j)
                    {
                        ws.rowIndex.push_back(j);
                        ws.values.push_back(f[j]);
                    }
                    for (int j = 0; j < 3; ++j)
                    {
                        ws.rowIndex.push_back(3 + j);
                        ws.values.push_back(m[j]);
                    }
                    ws.rowIndex.push_back(6 + i);
                    ws.values.push_back(k == 0 ? -mu : 1.0);
                }
                if (active[static_cast<std::size_t>(i)])
                {
                    ws.colLower[static_cast<std::size_t>(5 * i)] = options.fingerForce;
                    ws.colUpper[static_cast<std::size_t>(5 * i)] = options.fingerForce * options.forceRatio;
                }
                ws.rowLower[static_cast<std::size_t>(6 + i)] = -COIN_DBL_MAX;  // sum of tangential parts <= mu f_n
            }
            ws.colStart.push_back(static_cast<int>(ws.rowIndex.size()));
            for (double load : loads)
            {
                // the contact forces carry the weight: sum f = load * up, zero torque about the centre of mass
                for (int j = 0; j < 3; ++j)
                    ws.rowLower[static_cast<std::size_t>(j)] = ws.rowUpper[static_cast<std::size_t>(j)] = load * up[j];
                if (!ws.clp)
                    ws.clp.reset(new ClpSimplex);
                ClpSimplex &clp = *ws.clp;
                int status = -1;
                try
                {
                    clp.setLogLevel(0);
                    clp.loadProblem(cols, rows, ws.colStart.data(), ws.rowIndex.data(), ws.values.data(),
                                    ws.colLower.data(), ws.colUpper.data(), ws.objective.data(), ws.rowLower.data(),
                                    ws.rowUpper.data());
                    clp.setLogLevel(0);
                    clp.setMaximumIterations(1000);
                    clp.primal(0);
                    status = clp.status();
                }
                catch (const CoinError &)
                {
                    status = -1;
                }
                if (status != 0)
                {
                    ws.clp.reset();  // nothing of an infeasible or failed solve is kept
                    return false;
                }
            }
            return true;
        }
    }  // namespace

    bool squeezeBalance(const std::vector<Contact> &contacts, const std::vector<char> &active,
                        const SqueezeBalanceOptions &options)
    {
        return squeezeBalanceImpl(contacts, active, options, true);
    }

    bool squeezeBalanceClp(const std::vector<Contact> &contacts, const std::vector<char> &active,
                           const SqueezeBalanceOptions &options)
    {
        return squeezeBalanceImpl(contacts, active, options, false);
    }
}  // namespace ompl_grasp
