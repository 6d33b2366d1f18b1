/* Tests for the fast exact LP path of checkForceClosure() against the Clp reference path (checkForceClosureClp). */
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <gtest/gtest.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/validity/detail/grasp_quality_detail.h"
#include "ompl_grasp/validity/grasp_quality.h"

using namespace ompl_grasp;

namespace
{
    Eigen::Vector3d randomUnit(ompl::RNG &rng)
    {
        Eigen::Vector3d v(rng.gaussian01(), rng.gaussian01(), rng.gaussian01());
        return v.normalized();
    }

    Contact sphereContact(Eigen::Vector3d d, double mu, double r = 0.05)
    {
        d.normalize();
        Contact c;
        c.position = r * d;
        c.normal = -d;
        c.mu = mu;
        return c;
    }

    /** Random contacts on an ellipsoid (radii 3-6 cm), normals perturbed from the inward radial direction, contacts
        clustered about a random axis by a random amount: roughly half of the sets are frictional form closure. */
    std::vector<Contact> randomContacts(ompl::RNG &rng, int count)
    {
        const Eigen::Vector3d radii(rng.uniformReal(0.03, 0.06), rng.uniformReal(0.03, 0.06),
                                    rng.uniformReal(0.03, 0.06));
        const double spread = rng.uniformReal(0.3, 1.0);
        const Eigen::Vector3d axis = randomUnit(rng);
        std::vector<Contact> cs;
        for (int i = 0; i < count; ++i)
        {
            Eigen::Vector3d d = randomUnit(rng);
            d = (spread * d + (1.0 - spread) * axis).normalized();
            Contact c;
            c.position = radii.cwiseProduct(d);
            c.normal = (-d + 0.3 * randomUnit(rng) * rng.uniformReal(0.0, 1.0)).normalized();
            if (c.normal.dot(d) > -0.2)
                c.normal = -d;
            c.mu = rng.uniformReal(0.05, 1.2);
            if (rng.uniform01() < 0.3)
                c.tangent = randomUnit(rng).cross(c.normal);
            cs.push_back(c);
        }
        return cs;
    }

    ForceClosureOptions randomOptions(ompl::RNG &rng, int i)
    {
        ForceClosureOptions o;
        o.model = i % 2 == 0 ? ContactModel::SoftFinger : ContactModel::PointWithFriction;
        const int sides[] = {3, 4, 5, 6, 8, 12};
        o.pyramidSides = sides[rng.uniformInt(0, 5)];
        o.torsionalFriction = rng.uniformReal(0.02, 0.5);
        o.center = 0.01 * randomUnit(rng) * rng.uniform01();
        o.torqueScale = rng.uniform01() < 0.5 ? 0.0 : rng.uniformReal(0.02, 0.2);
        return o;
    }

    /** Agreement statistics of one comparison run. */
    struct Agreement
    {
        int sets = 0;
        int closure = 0;
        int noClosure = 0;
        double worstRelative = 0.0;

        void add(double fast, double reference)
        {
            worstRelative = std::max(worstRelative, std::abs(fast - reference) / std::max(1.0, std::abs(reference)));
        }

        std::string text() const
        {
            std::ostringstream os;
            os << sets << " sets, " << closure << " closure, " << noClosure << " not, worst relative difference "
               << worstRelative;
            return os.str();
        }
    };

    /** The fast and the Clp path agree on \a cs with \a o: rank, margins (1e-9 relative) and both decisions. */
    void expectAgreement(const std::vector<Contact> &cs, const ForceClosureOptions &o, GraspQualityWorkspace &fastWs,
                         GraspQualityWorkspace &clpWs, Agreement &stats, const std::string &what)
    {
        const ForceClosureResult fast = checkForceClosure(cs, o, fastWs);
        const ForceClosureResult clp = checkForceClosureClp(cs, o, clpWs);
        EXPECT_EQ(fast.rankG, clp.rankG) << what;
        EXPECT_NEAR(fast.formClosureMargin, clp.formClosureMargin, 1e-9 * std::max(1.0, clp.formClosureMargin))
            << what;
        EXPECT_NEAR(fast.internalForceMargin, clp.internalForceMargin, 1e-9 * std::max(1.0, clp.internalForceMargin))
            << what;
        EXPECT_EQ(fast.frictionalFormClosure, clp.frictionalFormClosure) << what;
        EXPECT_EQ(fast.forceClosure, clp.forceClosure) << what;
        stats.add(fast.formClosureMargin, clp.formClosureMargin);
        stats.add(fast.internalForceMargin, clp.internalForceMargin);
        ++stats.sets;
        (clp.forceClosure ? stats.closure : stats.noClosure)++;
    }

    /** G in LP variables (torsion column (0; n), i.e. physical G times L there) with torque scale \a L. */
    Eigen::MatrixXd lpGraspMatrix(const std::vector<Contact> &cs, const ForceClosureOptions &o, double L)
    {
        Eigen::MatrixXd g = graspMatrix(cs, o.center, o.model, L);
        if (o.model == ContactModel::SoftFinger)
            for (Eigen::Index j = 3; j < g.cols(); j += 4)
                g.col(j) *= L;
        return g;
    }

    /** The unit inward face normals of grasp_quality.h (ForceClosureOptions), per contact faces x (3|4), row-major. */
    std::vector<double> faceRows(const std::vector<Contact> &cs, const ForceClosureOptions &o)
    {
        const bool soft = o.model == ContactModel::SoftFinger;
        const double b = o.torsionalFriction;
        std::vector<double> rows;
        for (const Contact &c : cs)
        {
            const double r = c.mu * std::cos(M_PI / o.pyramidSides);
            for (int k = 0; k < o.pyramidSides; ++k)
            {
                const double phi = (2.0 * k + 1.0) * M_PI / o.pyramidSides;
                if (!soft)
                {
                    const double inv = 1.0 / std::sqrt(r * r + 1.0);
                    rows.insert(rows.end(), {r * inv, -std::cos(phi) * inv, -std::sin(phi) * inv});
                    continue;
                }
                const double inv = 1.0 / std::sqrt(r * r * b * b + b * b + r * r);
                for (int sign = 1; sign >= -1; sign -= 2)
                    rows.insert(rows.end(), {r * b * inv, -b * std::cos(phi) * inv, -b * std::sin(phi) * inv,
                                             -sign * r * inv});
            }
        }
        return rows;
    }

    Eigen::MatrixXd nullSpace(const Eigen::MatrixXd &a)
    {
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
        const Eigen::Index rank = (svd.singularValues().array() > 1e-10 * svd.singularValues()(0)).count();
        return svd.matrixV().rightCols(a.cols() - rank);
    }
}  // namespace

TEST(ForceClosureFastLp, MatchesClpOnRandomSets)
{
    ompl::RNG rng(4242);
    GraspQualityWorkspace fastWs;
    GraspQualityWorkspace clpWs;
    Agreement stats;
    for (int i = 0; i < 800; ++i)
    {
        const int count = 2 + i % 7;  // 2..8 contacts
        const auto cs = randomContacts(rng, count);
        const ForceClosureOptions o = randomOptions(rng, i / 7);
        expectAgreement(cs, o, fastWs, clpWs, stats, "set " + std::to_string(i));
    }
    EXPECT_GT(stats.closure, 200);
    EXPECT_GT(stats.noClosure, 200);
    EXPECT_EQ(fastWs.forceClosureFallbackCount(), 0u);  // every LP really went through the fast path
    EXPECT_GT(fastWs.forceClosureFastSolveCount(), 500u);
    EXPECT_EQ(clpWs.forceClosureFastSolveCount(), 0u);  // and the reference never did
    RecordProperty("agreement", stats.text());
}

TEST(ForceClosureFastLp, MatchesClpWithHandJacobians)
{
    // Jacobians of every kind: random with n_q from 0 to more than m - 6 (N(G) and N(J^T) meet in a subspace of any
    // dimension, including 0), with duplicated and zero columns (rank-deficient J^T), G^T plus random columns
    // (every internal force uncontrollable but some), and columns in N(G) (controllable internal forces).
    ompl::RNG rng(777);
    GraspQualityWorkspace fastWs;
    GraspQualityWorkspace clpWs;
    Agreement stats;
    int lp3Closure = 0;
    int lp3NoClosure = 0;
    for (int i = 0; i < 600; ++i)
    {
        const int count = 2 + i % 7;
        const auto cs = randomContacts(rng, count);
        ForceClosureOptions o = randomOptions(rng, i / 7);
        const int per = o.model == ContactModel::SoftFinger ? 4 : 3;
        const int m = per * count;
        Eigen::MatrixXd jac;
        const int kind = i % 4;
        const int nq = rng.uniformInt(0, m);
        if (kind == 0)
            jac = Eigen::MatrixXd::Random(m, nq);
        else if (kind == 1)
        {
            jac = Eigen::MatrixXd::Random(m, nq + 3);
            if (nq > 0)
            {
                jac.col(nq) = jac.col(0) * 3.0;                  // duplicate direction
                jac.col(nq + 1) = jac.col(0) - 0.5 * jac.col(nq - 1);  // dependent combination
            }
            jac.col(nq + 2).setZero();
        }
        else if (kind == 2)
        {
            const Eigen::MatrixXd g = graspMatrix(cs, o.center, o.model);
            jac.resize(m, 6 + nq / 2);
            jac << g.transpose(), Eigen::MatrixXd::Random(m, nq / 2);
        }
        else
        {
            const Eigen::MatrixXd n = nullSpace(graspMatrix(cs, o.center, o.model));
            const int take = std::min<int>(static_cast<int>(n.cols()), rng.uniformInt(0, static_cast<int>(n.cols())));
            jac = n.leftCols(take) * 10.0;  // joint units are arbitrary
        }
        o.handJacobian = &jac;
        expectAgreement(cs, o, fastWs, clpWs, stats, "set " + std::to_string(i) + " kind " + std::to_string(kind));
        const ForceClosureResult r = checkForceClosure(cs, o, fastWs);
        if (r.frictionalFormClosure)  // LP3 ran
            (r.forceClosure ? lp3Closure : lp3NoClosure)++;
    }
    EXPECT_GT(lp3Closure, 50);
    EXPECT_GT(lp3NoClosure, 50);
    EXPECT_EQ(fastWs.forceClosureFallbackCount(), 0u);
    RecordProperty("agreement", stats.text() + ", LP3 ran " + std::to_string(lp3Closure + lp3NoClosure) +
                                    " times (" + std::to_string(lp3Closure) + " closure)");
}

TEST(ForceClosureFastLp, SymmetricDegenerateGraspsNeedNoFallback)
{
    // Highly degenerate LPs: at the symmetric optimum every face of every cone is at the same distance, so every
    // constraint is active; pivots are all degenerate and the anti-cycling rule must terminate.
    GraspQualityWorkspace fastWs;
    GraspQualityWorkspace clpWs;
    Agreement stats;
    for (int sides : {3, 4, 6, 8, 16, 32})
        for (ContactModel model : {ContactModel::PointWithFriction, ContactModel::SoftFinger})
        {
            ForceClosureOptions o;
            o.model = model;
            o.pyramidSides = sides;
            std::vector<Contact> octahedral;
            for (int k = 0; k < 3; ++k)
                for (int s = -1; s <= 1; s += 2)
                {
                    Contact c = sphereContact(s * Eigen::Vector3d::Unit(k), 0.6, 0.04);
                    c.tangent = Eigen::Vector3d::Unit((k + 1) % 3);
                    octahedral.push_back(c);
                }
            std::vector<Contact> equator;
            for (int k = 0; k < 5; ++k)
                equator.push_back(sphereContact({std::cos(0.4 * M_PI * k), std::sin(0.4 * M_PI * k), 0.0}, 0.4));
            const std::vector<Contact> tetra = {sphereContact({1, 1, 1}, 0.3), sphereContact({1, -1, -1}, 0.3),
                                                sphereContact({-1, 1, -1}, 0.3), sphereContact({-1, -1, 1}, 0.3)};
            const std::vector<Contact> *sets[] = {&octahedral, &equator, &tetra};
            for (const std::vector<Contact> *cs : sets)
                expectAgreement(*cs, o, fastWs, clpWs, stats, "sides " + std::to_string(sides));
        }
    EXPECT_EQ(fastWs.forceClosureFallbackCount(), 0u);
    RecordProperty("agreement", stats.text());
}

TEST(ForceClosureFastLp, ClpPathPassesTheTextbookCases)
{
    // The reference path gives the closed-form margins of test_grasp_quality.cpp's textbook grasps too.
    const std::vector<Contact> tetra = {sphereContact({1, 1, 1}, 0.5), sphereContact({1, -1, -1}, 0.5),
                                        sphereContact({-1, 1, -1}, 0.5), sphereContact({-1, -1, 1}, 0.5)};
    const double r = 0.5 * std::cos(M_PI / 8);
    ForceClosureOptions point;
    point.model = ContactModel::PointWithFriction;
    const ForceClosureResult p = checkForceClosureClp(tetra, point);
    EXPECT_TRUE(p.forceClosure);
    EXPECT_NEAR(p.formClosureMargin, r / std::sqrt(1 + r * r), 1e-9);
    const ForceClosureResult s = checkForceClosureClp(tetra);
    EXPECT_NEAR(s.formClosureMargin, r * 0.1 / std::sqrt(r * r * 0.01 + 0.01 + r * r), 1e-9);
    GraspQualityWorkspace ws;
    const ForceClosureResult f = checkForceClosure(tetra, point, ws);
    EXPECT_NEAR(f.formClosureMargin, r / std::sqrt(1 + r * r), 1e-12);
    EXPECT_EQ(ws.forceClosureFallbackCount(), 0u);
}

TEST(ForceClosureFastLp, IterationCapFallsBackToClp)
{
    // lpIterationLimit caps the fast path too: with a cap of 1 pivot the fast path stops and hands the LP to Clp,
    // which needs more and reports the failure as ompl_grasp::Error (never as "no closure").
    std::vector<Contact> cs;
    for (int k = 0; k < 5; ++k)
        cs.push_back(sphereContact({std::cos(0.4 * M_PI * k), std::sin(0.4 * M_PI * k), 0.3 * (k % 2)}, 0.7));
    ForceClosureOptions o;
    o.lpIterationLimit = 1;
    GraspQualityWorkspace ws;
    try
    {
        checkForceClosure(cs, o, ws);
        ADD_FAILURE() << "expected ompl_grasp::Error";
    }
    catch (const Error &e)
    {
        EXPECT_NE(std::string(e.what()).find("Clp did not solve LP2"), std::string::npos) << e.what();
    }
    EXPECT_EQ(ws.forceClosureFallbackCount(), 1u);
    // a generous limit: both paths solve, no further fallback
    o.lpIterationLimit = 10000;
    const ForceClosureResult fast = checkForceClosure(cs, o, ws);
    EXPECT_NEAR(fast.formClosureMargin, checkForceClosureClp(cs, o).formClosureMargin, 1e-9);
    EXPECT_EQ(ws.forceClosureFallbackCount(), 1u);
}

TEST(ForceClosureFastLp, FaceFormCrossCheck)
{
    // LP2 solved a third way: the face form (null-space reduction of G lambda = 0, the cone faces as rows) by
    // detail::solveMarginLp agrees with the generator form that checkForceClosure() uses and with Clp.
    ompl::RNG rng(99);
    detail::FastLpScratch scratch;
    GraspQualityWorkspace ws;
    int compared = 0;
    int positive = 0;
    for (int i = 0; i < 300; ++i)
    {
        const int count = 3 + i % 6;
        const auto cs = randomContacts(rng, count);
        ForceClosureOptions o = randomOptions(rng, i);
        o.torqueScale = 0.05;
        const ForceClosureResult fast = checkForceClosure(cs, o, ws);
        if (fast.rankG < 6)
            continue;
        const Eigen::MatrixXd g = lpGraspMatrix(cs, o, o.torqueScale);
        const std::vector<double> faces = faceRows(cs, o);
        detail::MarginLp lp;
        lp.contacts = count;
        lp.perContact = o.model == ContactModel::SoftFinger ? 4 : 3;
        lp.g = g.data();
        lp.faceRows = faces.data();
        lp.faces = o.model == ContactModel::SoftFinger ? 2 * o.pyramidSides : o.pyramidSides;
        lp.iterationLimit = 10000;
        double widest = o.model == ContactModel::SoftFinger ? o.torsionalFriction : 0.0;
        for (const Contact &c : cs)
            widest = std::max(widest, c.mu);
        lp.coneBound = std::sqrt(1.0 + widest * widest);
        const detail::MarginLpResult face = detail::solveMarginLp(lp, scratch);
        ASSERT_EQ(face.status, detail::MarginLpStatus::Solved) << "set " << i << ": " << face.trouble;
        EXPECT_NEAR(face.margin, fast.formClosureMargin, 1e-9 * std::max(1.0, face.margin)) << "set " << i;
        EXPECT_NEAR(face.margin, checkForceClosureClp(cs, o).formClosureMargin, 1e-9 * std::max(1.0, face.margin))
            << "set " << i;
        ++compared;
        positive += face.margin > 1e-9 ? 1 : 0;
    }
    EXPECT_GT(compared, 250);
    EXPECT_GT(positive, 80);
    EXPECT_EQ(ws.forceClosureFallbackCount(), 0u);
}

TEST(ForceClosureFastLp, RankMatchesJacobiSvdOfG)
{
    // Step 1 on random and degenerate sets (coincident and collinear points, 2 contacts, contacts at the centre)
    // with several rank tolerances: rankG is the number of singular values of G (LP variables) above the tolerance
    // times the largest. Sets within 1% of the threshold are skipped (either answer is right there).
    ompl::RNG rng(31);
    int checked = 0;
    int deficient = 0;
    for (int i = 0; i < 400; ++i)
    {
        const int count = 1 + i % 6;
        auto cs = randomContacts(rng, count);
        const int kind = i % 5;
        if (kind == 1)
            for (Contact &c : cs)
                c.position = cs[0].position;  // one point: torques only from torsion
        else if (kind == 2)
            for (std::size_t k = 1; k < cs.size(); ++k)
                cs[k].position = cs[0].position * (1.0 - 0.3 * static_cast<double>(k));  // collinear with 0
        else if (kind == 3)
            for (Contact &c : cs)
                c.position.setZero();
        ForceClosureOptions o = randomOptions(rng, i);
        o.torqueScale = 0.05;
        const double tolerances[] = {1e-9, 0.0, 1e-3, 0.1};
        o.rankTolerance = tolerances[i % 4];
        const Eigen::MatrixXd g = lpGraspMatrix(cs, o, o.torqueScale);
        const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(g).singularValues();
        const double threshold = o.rankTolerance * sigma(0);
        bool borderline = false;
        int expected = 0;
        for (Eigen::Index k = 0; k < sigma.size(); ++k)
        {
            borderline = borderline || (sigma(k) > 0.99 * threshold && sigma(k) < 1.01 * threshold) ||
                         (o.rankTolerance == 0.0 && sigma(k) < 1e-12 * sigma(0));
            expected += sigma(k) > threshold ? 1 : 0;
        }
        if (borderline)
            continue;
        EXPECT_EQ(checkForceClosure(cs, o).rankG, expected) << "set " << i << " kind " << kind;
        ++checked;
        deficient += expected < 6 ? 1 : 0;
    }
    EXPECT_GT(checked, 300);
    EXPECT_GT(deficient, 100);
}

TEST(ForceClosureFastLp, FrictionlessContactGivesExactZero)
{
    // One frictionless contact makes LP2's d* exactly 0 (its linearised cone has an empty interior); the fast path
    // returns 0 without solving, Clp a value within its tolerance.
    std::vector<Contact> cs = {sphereContact({1, 1, 1}, 0.5), sphereContact({1, -1, -1}, 0.5),
                               sphereContact({-1, 1, -1}, 0.5), sphereContact({-1, -1, 1}, 0.0)};
    for (ContactModel model : {ContactModel::PointWithFriction, ContactModel::SoftFinger})
    {
        ForceClosureOptions o;
        o.model = model;
        const ForceClosureResult fast = checkForceClosure(cs, o);
        EXPECT_EQ(fast.rankG, 6);
        EXPECT_EQ(fast.formClosureMargin, 0.0);
        EXPECT_FALSE(fast.forceClosure);
        EXPECT_LT(checkForceClosureClp(cs, o).formClosureMargin, 1e-9);
    }
}

TEST(ForceClosureFastLp, SolversReportTroubleInsteadOfWrongAnswers)
{
    // The fast solvers on their own: certified answers on a textbook grasp, and trouble (never a wrong margin) for a
    // tiny iteration limit and for a rank-deficient G (the caller checks rank(G) = 6 first).
    detail::FastLpScratch scratch;
    const std::vector<Contact> cs = {sphereContact({1, 1, 1}, 0.5), sphereContact({1, -1, -1}, 0.5),
                                     sphereContact({-1, 1, -1}, 0.5), sphereContact({-1, -1, 1}, 0.5)};
    ForceClosureOptions o;
    o.model = ContactModel::PointWithFriction;
    o.pyramidSides = 4;
    o.torqueScale = 0.05;
    const Eigen::MatrixXd g = lpGraspMatrix(cs, o, o.torqueScale);
    const double r = 0.5 * std::cos(M_PI / 4);
    const double axis = r / std::sqrt(r * r + 1);  // equal unit normal forces are in equilibrium: d* = axis margin

    const std::vector<double> faces = faceRows(cs, o);
    detail::MarginLp lp;
    lp.contacts = 4;
    lp.perContact = 3;
    lp.g = g.data();
    lp.faceRows = faces.data();
    lp.faces = 4;
    lp.iterationLimit = 10000;
    lp.coneBound = std::sqrt(1.25);
    detail::MarginLpResult res = detail::solveMarginLp(lp, scratch);
    ASSERT_EQ(res.status, detail::MarginLpStatus::Solved) << res.trouble;
    EXPECT_EQ(res.nullity, 6);
    EXPECT_NEAR(res.margin, axis, 1e-12);

    std::vector<double> generators;
    for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 4; ++k)
            generators.insert(generators.end(),
                              {1.0, 0.5 * std::cos(0.5 * M_PI * k), 0.5 * std::sin(0.5 * M_PI * k)});
    const std::vector<double> margins(4, axis);
    detail::FormClosureLp gen;
    gen.contacts = 4;
    gen.perContact = 3;
    gen.g = g.data();
    gen.generators = generators.data();
    gen.generatorsPerContact = 4;
    gen.axisMargin = margins.data();
    gen.iterationLimit = 10000;
    res = detail::solveFormClosureLp(gen, scratch);
    ASSERT_EQ(res.status, detail::MarginLpStatus::Solved) << res.trouble;
    EXPECT_NEAR(res.margin, axis, 1e-12);

    lp.iterationLimit = 0;
    res = detail::solveMarginLp(lp, scratch);
    EXPECT_EQ(res.status, detail::MarginLpStatus::Trouble);
    EXPECT_STREQ(res.trouble, "iteration cap reached");
    gen.iterationLimit = 0;
    res = detail::solveFormClosureLp(gen, scratch);
    EXPECT_EQ(res.status, detail::MarginLpStatus::Trouble);
    EXPECT_STREQ(res.trouble, "iteration cap reached");

    Eigen::MatrixXd flat = g;
    flat.row(5) = flat.row(4);  // rank 5
    lp.g = flat.data();
    lp.iterationLimit = 10000;
    res = detail::solveMarginLp(lp, scratch);
    EXPECT_EQ(res.status, detail::MarginLpStatus::Trouble);
    EXPECT_STREQ(res.trouble, "rows of G numerically dependent");
}
