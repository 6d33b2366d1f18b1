/* ompl_grasp: the seed's force-closure test (rank of G, LP2, LP3) with COIN-OR Clp. */
#include <algorithm>
#include <cmath>
#include <sstream>

#include <ClpSimplex.hpp>
#include <ClpPrimalColumnDantzig.hpp>
#include <CoinError.hpp>
#include <CoinFinite.hpp>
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

        /** Singular values of the 6 x m matrix \a g (column-major): Givens QR of G^T into a 6 x 6 R, then
            Jacobi SVD of R (fixed size, allocation-free, backward stable). */
        Eigen::Matrix<double, 6, 1> singularValues(const double *g, int m)
        {
            Eigen::Matrix<double, 6, 6> r = Eigen::Matrix<double, 6, 6>::Zero();
            for (int j = 0; j < m; ++j)
            {
                double row[6];
                std::copy(g + 6 * j, g + 6 * j + 6, row);
                for (int k = 0; k < 6; ++k)
                {
                    if (row[k] == 0.0)
                        continue;
                    const double h = std::hypot(r(k, k), row[k]);
                    const double c = r(k, k) / h;
                    const double s = row[k] / h;
                    for (int l = k; l < 6; ++l)
                    {
                        const double a = r(k, l);
                        r(k, l) = c * a + s * row[l];
                        row[l] = -s * a + c * row[l];
                    }
                }
            }
            Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>> svd(r);
            return svd.singularValues();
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
                // Clp's persistent arrays (setPersistenceFlag) cannot grow safely (ClpSimplex::createRim asserts
                // when a later model is larger): a larger LP gets a fresh model sized for it
                if (!ws_.clp || rows > ws_.clpRows || cols > ws_.clpColumns)
                {
                    ws_.clp.reset(new ClpSimplex);
                    // Dantzig pricing: about 10% fewer instructions than steepest edge on these small LPs
                    ClpPrimalColumnDantzig pricing;
                    ws_.clp->setPrimalColumnPivotAlgorithm(pricing);
                    ws_.clpRows = rows;
                    ws_.clpColumns = cols;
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
                    clp.setPersistenceFlag(1);
                    clp.setMaximumIterations(iterationLimit);
                    // keep Clp's work arrays and factorization areas between solves (persistence 1 and
                    // startFinishOptions 1): otherwise every solve re-allocates about 1 MB
                    clp.primal(0, 1);
                    status = clp.status();
                    secondary = clp.secondaryStatus();
                }
                catch (const CoinError &e)
                {
                    coinMessage = e.className() + "::" + e.methodName() + ": " + e.message();
                }
                if (status != 0)
                {
                    // a stopped or failed Clp model keeps inconsistent persistent arrays (its createRim()
                    // asserts on the next solve): start the next solve from a fresh model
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

    ForceClosureResult checkForceClosure(const std::vector<Contact> &contacts, const ForceClosureOptions &options)
    {
        return checkForceClosure(contacts, options, detail::threadWorkspace());
    }

    ForceClosureResult checkForceClosure(const std::vector<Contact> &contacts, const ForceClosureOptions &options,
                                         GraspQualityWorkspace &workspace)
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
        const Eigen::Matrix<double, 6, 1> sigma = singularValues(ws.gLp.data(), m);
        const double threshold = options.rankTolerance * sigma(0);
        for (int k = 0; k < 6; ++k)
            result.rankG += sigma(k) > threshold ? 1 : 0;
        if (result.rankG < 6)
            return result;

        const double inf = COIN_DBL_MAX;

        // Step 2: LP2 (variables lambda (free), d >= 0; rows G lambda = 0, F lambda - d >= 0, e lambda <= n_c)
        const int faces = soft ? 2 * options.pyramidSides : options.pyramidSides;
        ws.faceRows.resize(static_cast<std::size_t>(faces) * per * nc);
        for (int i = 0; i < nc; ++i)
            writeFaceRows(ws.frames[i], options.pyramidSides, soft, options.torsionalFriction,
                          ws.faceRows.data() + static_cast<std::size_t>(faces) * per * i);
        {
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
            result.formClosureMargin = lp.solve("LP2", options.lpIterationLimit, contacts, options, torqueScale);
        }
        result.frictionalFormClosure = result.formClosureMargin > options.marginTolerance;
        if (!result.frictionalFormClosure || options.handJacobian == nullptr)
        {
            result.forceClosure = result.frictionalFormClosure;
            return result;
        }

        // Step 3: LP3 (rows G lambda = 0, J^T lambda = 0, f_n,i - d >= 0, e lambda <= n_c). The LP variables
        // carry m_n / L, so the torsion rows of J are multiplied by L.
        const Eigen::MatrixXd &jac = *options.handJacobian;
        const int nq = static_cast<int>(jac.cols());
        {
            LpBuilder lp(ws);
            const int normalRow = 6 + nq;
            const int eRow = normalRow + nc;
            for (int j = 0; j < m; ++j)
            {
                const int i = j / per;
                const int comp = j % per;
                const double scale = comp == 3 ? torqueScale : 1.0;
                lp.beginColumn(-inf, inf, 0.0);
                for (int r = 0; r < 6; ++r)
                    lp.add(r, ws.gLp[6 * j + r]);
                for (int q = 0; q < nq; ++q)
                    lp.add(6 + q, jac(j, q) * scale);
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
            result.internalForceMargin = lp.solve("LP3", options.lpIterationLimit, contacts, options, torqueScale);
        }
        result.forceClosure = !(result.internalForceMargin > options.marginTolerance);
        return result;
    }
}  // namespace ompl_grasp
