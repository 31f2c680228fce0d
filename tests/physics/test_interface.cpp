// The slider of a particle on a rigid wall: elastic below its strength, slipping at it.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "hmsph/physics/interface.hpp"

using namespace hmsph;

namespace {
const Vector3 kUp(0, 0, 1);
}

TEST(WallShear, BelowTheStrengthTheForceIsTheSpringsAndTheNormalPartIsIgnored) {
    const double k = 250, strength = 1e-3;
    const Vector3 u(1e-6, -2e-6, 5e-4); // 5e-4 along the normal: no part in the force
    const Vector3 slip(0.5e-6, 0, 0);
    const WallShear w = wall_shear(u, slip, kUp, k, strength);
    EXPECT_FALSE(w.slipping);
    EXPECT_DOUBLE_EQ(w.force.x(), -k * 0.5e-6);
    EXPECT_DOUBLE_EQ(w.force.y(), k * 2e-6);
    EXPECT_EQ(w.force.z(), 0.0);
    EXPECT_EQ(w.slip, slip);
    EXPECT_EQ(w.dissipated, 0.0);
}

TEST(WallShear, BeyondTheStrengthItSlipsAgainstTheForceAndDissipatesStrengthTimesSlip) {
    const double k = 250, strength = 1e-3;
    const Vector3 u(3e-5, 4e-5, 0); // trial force 250 x 5e-5 = 12.5e-3 N, along -(3, 4)/5
    const WallShear w = wall_shear(u, Vector3::Zero(), kUp, k, strength);
    EXPECT_TRUE(w.slipping);
    EXPECT_NEAR(w.force.norm(), strength, 1e-15);
    EXPECT_NEAR(w.force.x(), -0.6 * strength, 1e-15);
    EXPECT_NEAR(w.force.y(), -0.8 * strength, 1e-15);
    // the spring is left at the strength: k |u - slip| = strength
    EXPECT_NEAR(k * (u - w.slip).norm(), strength, 1e-15);
    // the slip is along u: 5e-5 - strength / k = 4.6e-5 of it
    EXPECT_NEAR(w.slip.norm(), 5e-5 - strength / k, 1e-18);
    EXPECT_NEAR(w.slip.x() / w.slip.y(), 0.75, 1e-12);
    EXPECT_NEAR(w.dissipated, strength * (5e-5 - strength / k), 1e-20);
}

TEST(WallShear, AZeroStrengthGivesNoForceAndASlipThatFollows) {
    const Vector3 u(2e-5, -1e-5, 3e-6);
    const WallShear w = wall_shear(u, Vector3(1e-6, 0, 0), kUp, 100, 0);
    EXPECT_EQ(w.force, Vector3::Zero());
    EXPECT_EQ(w.slip, Vector3(2e-5, -1e-5, 0));
    EXPECT_EQ(w.dissipated, 0.0);
}

// Drawn out along x and back to zero, then round a circle: the work done on the slider is
// what it dissipated plus what its spring holds at the end, and while it slips the force
// stays at the strength.
TEST(WallShear, TheWorkDoneOnItIsTheDissipationPlusTheSpringsEnergy) {
    const double k = 400, strength = 2e-3; // yields at a stretch of 5e-6 m
    Vector3 slip = Vector3::Zero(), last = Vector3::Zero(), lastForce = Vector3::Zero();
    double work = 0, dissipated = 0;
    const int n = 20000;
    for (int i = 1; i <= 3 * n; ++i) {
        Vector3 u;
        if (i <= n) {
            u = Vector3(4e-5 * i / n, 0, 0);
        } else if (i <= 2 * n) {
            u = Vector3(4e-5 * (2 * n - i) / n, 0, 0);
        } else {
            const double a = 2 * M_PI * (i - 2 * n) / n;
            u = 2e-5 * Vector3(std::cos(a) - 1, std::sin(a), 0);
        }
        const WallShear w = wall_shear(u, slip, kUp, k, strength);
        if (w.slipping) {
            EXPECT_NEAR(w.force.norm(), strength, 1e-15);
        }
        work += -0.5 * (w.force + lastForce).dot(u - last); // trapezoid rule
        dissipated += w.dissipated;
        slip = w.slip;
        last = u;
        lastForce = w.force;
    }
    const double stored = lastForce.squaredNorm() / (2 * k);
    // out 3.5e-5 and back 3.0e-5 of slip at 2e-3 N, then 2 pi 2e-5 less the yield's corner
    EXPECT_GT(dissipated, strength * (3.5e-5 + 3.0e-5 + 0.9 * 2 * M_PI * 2e-5));
    EXPECT_NEAR(work, dissipated + stored, 1e-4 * work);
}

TEST(WallShear, BadArgumentsThrow) {
    const Vector3 u(1e-5, 0, 0);
    EXPECT_THROW(wall_shear(u, Vector3::Zero(), kUp, 0, 1), std::invalid_argument);
    EXPECT_THROW(wall_shear(u, Vector3::Zero(), kUp, NAN, 1), std::invalid_argument);
    EXPECT_THROW(wall_shear(u, Vector3::Zero(), kUp, 1, -1), std::invalid_argument);
    EXPECT_THROW(wall_shear(u, Vector3::Zero(), kUp, 1, INFINITY), std::invalid_argument);
    EXPECT_THROW(wall_shear(u, Vector3::Zero(), Vector3(0, 0, 2), 1, 1), std::invalid_argument);
}
