/* ompl_grasp: the grasp-quality hot paths allocate nothing after warm-up (global operator new is counted). */
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/validity/detail/grasp_quality_detail.h"
#include "ompl_grasp/validity/grasp_quality.h"
#include "contact_sets.h"

namespace
{
    std::atomic<long> allocations{0};
}  // namespace

// Counting replacements of the global allocation functions (this test binary only).
void *operator new(std::size_t size)
{
    allocations.fetch_add(1, std::memory_order_relaxed);
    if (void *p = std::malloc(size == 0 ? 1 : size))
        return p;
    throw std::bad_alloc();
}

void *operator new[](std::size_t size)
{
    return operator new(size);
}

void operator delete(void *p) noexcept
{
    std::free(p);
}

void operator delete[](void *p) noexcept
{
    std::free(p);
}

void operator delete(void *p, std::size_t) noexcept
{
    std::free(p);
}

void operator delete[](void *p, std::size_t) noexcept
{
    std::free(p);
}

using namespace ompl_grasp;

namespace
{
    std::vector<std::vector<Contact>> randomSets(int count, int contacts)
    {
        ompl::RNG rng(17);
        std::vector<std::vector<Contact>> sets;
        for (int s = 0; s < count; ++s)
        {
            std::vector<Contact> cs;
            for (int i = 0; i < contacts; ++i)
            {
                Eigen::Vector3d d(rng.gaussian01(), rng.gaussian01(), rng.gaussian01());
                d.normalize();
                Contact c;
                c.position = 0.05 * d;
                c.normal = -d;
                c.mu = rng.uniformReal(0.2, 1.0);
                cs.push_back(c);
            }
            sets.push_back(cs);
        }
        return sets;
    }
}  // namespace

TEST(GraspQualityAllocation, EpsilonAndHaradaAllocateNothingAfterWarmUp)
{
    const auto sets = randomSets(100, 5);
    std::vector<std::vector<Contact>> smaller;
    for (const auto &cs : sets)
        smaller.emplace_back(cs.begin(), cs.begin() + 4);
    GraspQualityWorkspace ws;
    double sum = 0.0;
    for (const auto &cs : sets)  // warm-up with the largest size
        sum += epsilonQuality(cs, Eigen::Vector3d::Zero(), 0.05, 8, ws) + haradaQuality(cs, Eigen::Vector3d::Zero(), 0.05, ws);
    const long before = allocations.load();
    for (int round = 0; round < 3; ++round)
        for (std::size_t i = 0; i < sets.size(); ++i)
        {
            sum += epsilonQuality(sets[i], Eigen::Vector3d::Zero(), 0.05, 8, ws);
            sum += epsilonQuality(smaller[i], Eigen::Vector3d::Zero(), 0.05, 8, ws);
            sum += haradaQuality(sets[i], Eigen::Vector3d::Zero(), 0.05, ws);
        }
    EXPECT_EQ(allocations.load() - before, 0);
    EXPECT_EQ(ws.epsilonFallbackCount(), 0u);
    EXPECT_TRUE(std::isfinite(sum));
}

TEST(GraspQualityAllocation, ThreadLocalOverloadsAllocateNothingAfterWarmUp)
{
    const auto sets = randomSets(50, 4);
    double sum = 0.0;
    for (const auto &cs : sets)
        sum += epsilonQuality(cs, Eigen::Vector3d::Zero(), 0.05) + haradaQuality(cs, Eigen::Vector3d::Zero(), 0.05);
    const long before = allocations.load();
    for (const auto &cs : sets)
        sum += epsilonQuality(cs, Eigen::Vector3d::Zero(), 0.05) + haradaQuality(cs, Eigen::Vector3d::Zero(), 0.05);
    EXPECT_EQ(allocations.load() - before, 0);
    EXPECT_TRUE(std::isfinite(sum));
}

TEST(GraspQualityAllocation, ForceClosureFastPathAllocatesNothingAfterWarmUp)
{
    // Both contact models, LP2 alone and LP2 + LP3 (locked joints J = 0 and a random J), 5 and 4 contacts. The
    // Jacobians are built before counting; the warm-up uses the largest sizes.
    const auto sets = randomSets(100, 5);
    std::vector<std::vector<Contact>> smaller;
    for (const auto &cs : sets)
        smaller.emplace_back(cs.begin(), cs.begin() + 4);
    ompl::RNG rng(5);
    std::vector<Eigen::MatrixXd> jacobians;
    for (int per : {3, 4})
        for (int count : {5, 4})
        {
            jacobians.push_back(Eigen::MatrixXd::Zero(per * count, 1));
            Eigen::MatrixXd random(per * count, 3);
            for (Eigen::Index r = 0; r < random.rows(); ++r)
                for (Eigen::Index c = 0; c < random.cols(); ++c)
                    random(r, c) = rng.gaussian01();
            jacobians.push_back(random);
        }
    auto options = [&](int variant, bool small) {
        ForceClosureOptions o;
        const bool soft = variant % 2 == 1;
        o.model = soft ? ContactModel::SoftFinger : ContactModel::PointWithFriction;
        const int which = variant / 2;  // 0: no J, 1: J = 0, 2: random J
        if (which > 0)
            o.handJacobian = &jacobians[4 * (soft ? 1 : 0) + 2 * (small ? 1 : 0) + (which - 1)];
        return o;
    };
    GraspQualityWorkspace ws;
    double sum = 0.0;
    int closure = 0;
    for (int variant = 0; variant < 6; ++variant)  // warm-up with the largest size
        for (const auto &cs : sets)
            sum += checkForceClosure(cs, options(variant, false), ws).formClosureMargin;
    const long before = allocations.load();
    for (int round = 0; round < 2; ++round)
        for (int variant = 0; variant < 6; ++variant)
            for (std::size_t i = 0; i < sets.size(); ++i)
            {
                const ForceClosureResult a = checkForceClosure(sets[i], options(variant, false), ws);
                const ForceClosureResult b = checkForceClosure(smaller[i], options(variant, true), ws);
                sum += a.formClosureMargin + a.internalForceMargin + b.formClosureMargin + b.internalForceMargin;
                closure += a.forceClosure ? 1 : 0;
            }
    EXPECT_EQ(allocations.load() - before, 0);
    EXPECT_EQ(ws.forceClosureFallbackCount(), 0u);  // Clp (which allocates) never ran
    EXPECT_GT(closure, 100);
    EXPECT_TRUE(std::isfinite(sum));

    // the thread_local overload too
    for (const auto &cs : sets)
        sum += checkForceClosure(cs).formClosureMargin;
    const long threadBefore = allocations.load();
    for (const auto &cs : sets)
        sum += checkForceClosure(cs).formClosureMargin;
    EXPECT_EQ(allocations.load() - threadBefore, 0);
    EXPECT_TRUE(std::isfinite(sum));
}

TEST(GraspQualityAllocation, SqueezeBalanceFastPathAllocatesNothingAfterWarmUp)
{
    // three-fingertip ball pinches below, at and above the equator (held and not held), and a palm-like passive one
    std::vector<std::vector<Contact>> sets;
    for (int k = 0; k < 12; ++k)
        sets.push_back(ompl_grasp_test::ballPinch(-0.6 + 0.1 * k));
    const std::vector<char> fingers(3, 1), mixed = {1, 1, 0};
    SqueezeBalanceOptions o;
    o.frictionSafetyFactor = 1.25;
    int held = 0;
    for (const auto &cs : sets)  // warm-up
        held += squeezeBalance(cs, fingers, o) + squeezeBalance(cs, mixed, o);
    const long before = allocations.load();
    int heldAgain = 0;
    for (int round = 0; round < 3; ++round)
        for (const auto &cs : sets)
            heldAgain += squeezeBalance(cs, fingers, o) + squeezeBalance(cs, mixed, o);
    EXPECT_EQ(allocations.load() - before, 0);
    EXPECT_EQ(heldAgain, 3 * held);
    EXPECT_GT(held, 0);
    EXPECT_LT(held, 24);
}
