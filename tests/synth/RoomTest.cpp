#include "synth/Room.h"

#include "synth/Random.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace ictus::synth;

namespace
{

constexpr int rate = 44100;

/** A linear-phase band-pass FIR (Blackman-windowed sinc, 4097 taps: stop band below -70 dB, ~60 Hz transitions). */
std::vector<float> bandPass (double lo, double hi, int half = 2048)
{
    std::vector<float> h (std::size_t (2 * half + 1));
    for (int n = -half; n <= half; ++n)
    {
        auto sinc = [n] (double f) { return n == 0 ? 2 * f / rate : std::sin (2 * M_PI * f * n / rate) / (M_PI * n); };
        const double x = double (n + half) / (2 * half);
        const double w = 0.42 - 0.5 * std::cos (2 * M_PI * x) + 0.08 * std::cos (4 * M_PI * x);
        h[std::size_t (n + half)] = float (w * (sinc (hi) - sinc (lo)));
    }
    return h;
}

/** RT60 of one band of a room from `from` seconds on: the Schroeder backward integral of the band-passed responses
    (their energies summed: both channels), a least-squares line through its -5 to -35 dB part (T30), to -60 dB. */
double measureRt60 (const std::vector<std::vector<float>>& irs, double lo, double hi, double from)
{
    const int half = 2048;
    std::vector<double> power;
    for (const auto& ir : irs)
    {
        const std::vector<float> y = convolve (ir, bandPass (lo, hi, half));
        power.resize (y.size(), 0.0);
        for (std::size_t i = 0; i < y.size(); ++i)
            power[i] += double (y[i]) * y[i];
    }
    const auto start = std::size_t (from * rate) + std::size_t (half);
    std::vector<double> remaining (power.size() - start + 1, 0.0);
    for (std::size_t i = power.size(); i-- > start;)
        remaining[i - start] = remaining[i - start + 1] + power[i];
    double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
    for (std::size_t i = 0; i + 1 < remaining.size(); ++i)
    {
        const double db = 10 * std::log10 (remaining[i] / remaining[0]);
        if (db > -5 || db < -35)
            continue;
        const double t = double (i) / rate;
        sx += t, sy += db, sxx += t * t, sxy += t * db, n += 1;
    }
    const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    return -60.0 / slope;
}

/** Measuring bands well inside each decay band (an octave or more from the crossovers). */
constexpr double measureBands[3][2] { { 40, 350 }, { 1000, 2000 }, { 8000, 16000 } };

std::vector<Room> someRooms (int count)
{
    std::vector<Room> rooms;
    for (uint64_t seed = 0; int (rooms.size()) < count; ++seed)
        if (const Room r = drawRoom (mixSeed (seed)); ! r.dry())
            rooms.push_back (r);
    return rooms;
}

} // namespace

TEST (SynthRoom, ImpulseResponseDecaysWithItsDrawnRt60InEveryBand)
{
    // The first 12 rooms that are not dry, and the first large hall (mid RT60 > 2.2 s): the T30 of each band, measured
    // on both channels from after the early reflections and the filter's spread, is within 10 % of the drawn RT60 (15 %
    // in the low band, whose 40-350 Hz noise decays with fewer degrees of freedom: s.d. 2.8 % over 200 rooms, against
    // 1.6 % mid and 1.4 % high).
    std::vector<Room> rooms = someRooms (12);
    for (uint64_t seed = 100;; ++seed)
        if (const Room r = drawRoom (mixSeed (seed)); r.rt60[1] > 2.2)
        {
            rooms.push_back (r);
            break;
        }
    for (const Room& room : rooms)
    {
        const RoomResponse response = roomResponse (room, rate);
        const double from = room.preDelayMs / 1000.0 + 0.08 + 2048.0 / rate + 0.01;
        std::printf ("room (pre-delay %4.1f ms): RT60 drawn / measured", room.preDelayMs);
        for (int b = 0; b < 3; ++b)
        {
            const double measured = measureRt60 ({ response.centred (0), response.centred (1) }, measureBands[b][0],
                                                 measureBands[b][1], from);
            std::printf ("  %s %.3f / %.3f s",
                         b == 0   ? "low"
                         : b == 1 ? "mid"
                                  : "high",
                         room.rt60[std::size_t (b)], measured);
            EXPECT_NEAR (measured / room.rt60[std::size_t (b)], 1.0, b == 0 ? 0.15 : 0.1) << "band " << b;
        }
        std::printf ("\n");
    }
}

TEST (SynthRoom, SomeClipsAreDryAndADryRoomLeavesTheAudioUntouched)
{
    int dry = 0;
    Room dryRoom;
    for (uint64_t seed = 0; seed < 400; ++seed)
        if (const Room r = drawRoom (mixSeed (seed)); r.dry())
            ++dry, dryRoom = r;
    EXPECT_GT (dry, 40);
    EXPECT_LT (dry, 130);
    const RoomResponse response = roomResponse (dryRoom, rate);
    EXPECT_TRUE (response.own[0].empty() && response.own[1].empty() && response.cross[0].empty()
                 && response.cross[1].empty());
    Random rng (3);
    std::vector<float> left (5000), right (5000);
    for (std::size_t i = 0; i < left.size(); ++i)
        left[i] = float (rng.normal()), right[i] = float (rng.normal());
    const auto l0 = left, r0 = right;
    applyRoom (left, right, dryRoom, rate);
    EXPECT_EQ (left, l0);
    EXPECT_EQ (right, r0);
}

TEST (SynthRoom, DirectSoundComesFirstAtTheDrawnDirectToReverberantRatio)
{
    for (const Room& room : someRooms (10))
    {
        const RoomResponse response = roomResponse (room, rate);
        double reverberant = 0;
        for (int c = 0; c < 2; ++c)
        {
            const std::vector<float> ir = response.centred (c);
            EXPECT_NEAR (ir[0], 1.0f, 1e-6f) << "the direct sound at lag 0: the room delays nothing";
            const auto first = std::size_t (std::min (room.preDelayMs, 5.0) / 1000.0 * rate * 0.9);
            for (std::size_t i = 1; i < ir.size(); ++i)
            {
                if (i < first)
                {
                    ASSERT_LT (std::fabs (ir[i]), 0.01f) << "nothing before the pre-delay and the first reflection";
                }
                reverberant += 0.5 * double (ir[i]) * ir[i];
            }
        }
        EXPECT_NEAR (-10 * std::log10 (reverberant), room.drrDb, 0.5);
    }
}

TEST (SynthRoom, TailsAreDecorrelatedBetweenChannels)
{
    for (const Room& room : someRooms (4))
    {
        const RoomResponse response = roomResponse (room, rate);
        const std::vector<float> a = response.centred (0), b = response.centred (1);
        double ab = 0, aa = 0, bb = 0;
        for (auto i = std::size_t ((room.preDelayMs / 1000.0 + 0.1) * rate); i < a.size(); ++i)
            ab += double (a[i]) * b[i], aa += double (a[i]) * a[i], bb += double (b[i]) * b[i];
        EXPECT_LT (std::fabs (ab / std::sqrt (aa * bb)), 0.2);
    }
}

TEST (SynthConvolution, AnImpulseGivesTheKernelAndSignalsMatchTheDirectSum)
{
    // A short kernel (one partition, many blocks) and one longer than a partition (150000 > 2^16 samples: three).
    Random rng (11);
    for (std::size_t taps : { std::size_t (3000), std::size_t (150000) })
    {
        std::vector<float> h (taps), x (50000, 0.0f);
        for (float& v : h)
            v = float (rng.normal());
        x[777] = 1.0f;
        const std::vector<float> impulse = convolve (x, h);
        ASSERT_EQ (impulse.size(), x.size() + h.size() - 1);
        for (std::size_t i = 0; i < impulse.size(); ++i)
            ASSERT_NEAR (impulse[i], i >= 777 && i < 777 + h.size() ? h[i - 777] : 0.0f, 1e-4f) << taps << " " << i;

        for (float& v : x) // against the O(n m) sum, at every 7th (short) or 211th (long kernel) output
            v = float (rng.normal());
        const std::vector<float> fast = convolve (x, h);
        double worst = 0, scale = 0;
        for (std::size_t i = 0; i < fast.size(); i += taps < 10000 ? 7 : 211)
        {
            double direct = 0;
            for (std::size_t k = (i >= x.size() ? i - x.size() + 1 : 0); k < h.size() && k <= i; ++k)
                direct += double (h[k]) * x[i - k];
            worst = std::max (worst, std::fabs (direct - fast[i]));
            scale = std::max (scale, std::fabs (direct));
        }
        EXPECT_LT (worst, 1e-5 * scale) << taps;
    }
    EXPECT_TRUE (convolve ({}, { 1.0f }).empty());
}

TEST (SynthRoom, ApplyingTheRoomToImpulsesGivesItsResponse)
{
    Room room; // a hall whose response is longer than one partition of the convolution (2^16 samples)
    for (const Room& r : someRooms (20))
        if (r.rt60[1] > room.rt60[1])
            room = r;
    const RoomResponse response = roomResponse (room, rate);
    ASSERT_GT (response.own[0].size(), std::size_t (1) << 16);
    const std::size_t at = 1000, length = response.own[0].size() + at - 500; // the end rings past the cut
    for (int side : { -1, 0, 1 }) // both inputs (a centred source), then only the left, then only the right
    {
        std::vector<float> left (length, 0.0f), right (length, 0.0f);
        left[at] = side <= 0 ? 1.0f : 0.0f;
        right[at] = side >= 0 ? 1.0f : 0.0f;
        applyRoom (left, right, room, rate);
        ASSERT_EQ (left.size(), length);
        const std::vector<float> wantLeft = side == 0  ? response.centred (0)
                                            : side < 0 ? response.own[0]
                                                       : response.cross[0];
        const std::vector<float> wantRight = side == 0  ? response.centred (1)
                                             : side > 0 ? response.own[1]
                                                        : response.cross[1];
        for (std::size_t i = 0; i < length; ++i)
        {
            ASSERT_NEAR (left[i], i >= at ? wantLeft[i - at] : 0.0f, 2e-5f) << side << " " << i;
            ASSERT_NEAR (right[i], i >= at ? wantRight[i - at] : 0.0f, 2e-5f) << side << " " << i;
        }
    }
}
