// The recording chain applied after FluidSynth and the room: EQ, filters, background noise, mastering or peak level
// and soft clipping; WAV output.
#include "synth/Filters.h"
#include "synth/Random.h"
#include "synth/Render.h"

#include "core/AtomicFile.h"
#include "ictus/Error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace ictus::synth
{
using namespace detail;

RenderChain drawRenderChain (uint64_t seed)
{
    Random rng (seed);
    RenderChain c;
    c.reverbRoom = rng.uniform (0.1, 0.98);
    c.reverbDamp = rng.uniform (0.0, 0.9);
    c.reverbWidth = rng.uniform (0.2, 1.0);
    c.reverbLevel = rng.uniform (0.05, 1.0);
    c.chorus = rng.chance (0.25);
    c.lowShelfHz = rng.logUniform (60, 400);
    c.lowShelfDb = rng.uniform (-12, 8);
    c.peakHz = rng.logUniform (300, 5000);
    c.peakQ = rng.uniform (0.5, 2.0);
    c.peakDb = rng.uniform (-8, 8);
    c.highShelfHz = rng.logUniform (2000, 9000);
    c.highShelfDb = rng.uniform (-15, 6);
    c.lowpassHz = rng.chance (0.25) ? rng.logUniform (2500, 10000) : 0.0;
    c.highpassHz = rng.chance (0.3) ? rng.logUniform (50, 400) : 0.0;
    c.noiseSnrDb = rng.chance (0.75) ? rng.uniform (8, 50) : 0.0;
    c.noisePink = rng.uniform();
    c.noiseBrown = rng.uniform (0, 1 - c.noisePink);
    c.humDb = rng.chance (0.15) ? rng.uniform (-45, -20) : 0.0;
    c.humHz = rng.chance (0.5) ? 50.0 : 60.0;
    c.peakDbfs = rng.uniform (-30, -0.5);
    c.drive = rng.chance (0.2) ? rng.uniform (1, 6) : 0.0;
    c.noiseSeed = rng.next();
    c.room = drawRoom (rng.next());
    c.mastering = drawMastering (rng.next());
    const bool ensemble = rng.chance (0.9);
    const double spread = rng.uniform (10, 40), jitter = rng.uniform (1, 6);
    c.ensembleSpreadMs = ensemble ? spread : 0.0;
    c.noteJitterMs = ensemble ? jitter : 0.0;
    c.timingSeed = rng.next();
    const bool lossy = rng.chance (0.25);
    const bool mp3 = rng.chance (0.5);
    const int kbps = int (std::lround (rng.logUniform (48, 256)));
    c.codec = lossy ? (mp3 ? LossyCodec::mp3 : LossyCodec::aac) : LossyCodec::none;
    c.codecKbps = lossy ? kbps : 0;
    return c;
}

namespace
{

double rms (const std::vector<float>& a, const std::vector<float>& b)
{
    double sum = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        sum += 0.5 * (double (a[i]) * a[i] + double (b[i]) * b[i]);
    return std::sqrt (sum / double (std::max<std::size_t> (1, a.size())));
}

/** White, pink (Kellet) and brown noise mixed, unit RMS roughly, per channel. */
void addNoise (std::vector<float>& x, double level, const RenderChain& c, Random& rng)
{
    double p0 = 0, p1 = 0, p2 = 0, brown = 0;
    const double white = std::max (0.0, 1.0 - c.noisePink - c.noiseBrown);
    for (float& v : x)
    {
        const double w = rng.normal();
        p0 = 0.99765 * p0 + w * 0.0990460;
        p1 = 0.96300 * p1 + w * 0.2965164;
        p2 = 0.57000 * p2 + w * 1.0526913;
        brown = 0.998 * brown + 0.06 * w;
        const double n = white * w + c.noisePink * 0.3 * (p0 + p1 + p2 + 0.1848 * w) + c.noiseBrown * brown;
        v += float (level * n);
    }
}

/** The level without a loudness target: the peak at peakDbfs, soft-clipped when drive > 0. */
void setPeakLevel (StereoAudio& audio, const RenderChain& c)
{
    float peak = 1e-9f;
    for (auto* ch : { &audio.left, &audio.right })
        for (float v : *ch)
            peak = std::max (peak, std::fabs (v));
    const double gain = std::pow (10.0, c.peakDbfs / 20.0) / peak;
    for (auto* ch : { &audio.left, &audio.right })
        for (float& v : *ch)
            v = c.drive > 0 ? float (std::tanh (c.drive * v / peak) / std::tanh (c.drive) * peak * gain)
                            : float (v * gain);
}

} // namespace

void applyRenderChain (StereoAudio& audio, const RenderChain& c)
{
    const double rate = audio.sampleRate;
    std::vector<Biquad> filters { shelf (c.lowShelfHz, c.lowShelfDb, rate, false),
                                  peaking (c.peakHz, c.peakQ, c.peakDb, rate),
                                  shelf (c.highShelfHz, c.highShelfDb, rate, true) };
    if (c.lowpassHz > 0)
        filters.push_back (pass (c.lowpassHz, rate, false));
    if (c.highpassHz > 0)
        filters.push_back (pass (c.highpassHz, rate, true));
    for (auto* ch : { &audio.left, &audio.right })
        for (const Biquad& f : filters)
            f.run (*ch);

    const double signal = std::max (rms (audio.left, audio.right), 1e-6);
    Random rng (c.noiseSeed);
    if (c.noiseSnrDb > 0)
        for (auto* ch : { &audio.left, &audio.right })
            addNoise (*ch, signal * std::pow (10.0, -c.noiseSnrDb / 20.0), c, rng);
    if (c.humDb < 0)
        for (std::size_t i = 0; i < audio.left.size(); ++i)
        {
            const double t = i / rate, h = signal * std::pow (10.0, c.humDb / 20.0);
            const float v = float (h * (std::sin (2 * pi * c.humHz * t) + 0.5 * std::sin (6 * pi * c.humHz * t)));
            audio.left[i] += v;
            audio.right[i] += v;
        }

    if (! master (audio, c.mastering))
        setPeakLevel (audio, c);
    lossyRoundTrip (audio, c.codec, c.codecKbps);
}

void writeWav (const std::string& path, const StereoAudio& audio)
{
    writeFileAtomically (path,
                         [&] (const std::string& temp)
                         {
                             FILE* f = std::fopen (temp.c_str(), "wb");
                             if (f == nullptr)
                                 throw Error (temp, "cannot open for writing");
                             const uint32_t frames = uint32_t (audio.left.size()), bytes = frames * 4,
                                            rate = uint32_t (audio.sampleRate);
                             const uint32_t byteRate = rate * 4, chunk = 36 + bytes, fmtSize = 16;
                             const uint16_t pcm = 1, channels = 2, align = 4, bits = 16;
                             std::fwrite ("RIFF", 1, 4, f);
                             std::fwrite (&chunk, 4, 1, f);
                             std::fwrite ("WAVEfmt ", 1, 8, f);
                             std::fwrite (&fmtSize, 4, 1, f);
                             std::fwrite (&pcm, 2, 1, f);
                             std::fwrite (&channels, 2, 1, f);
                             std::fwrite (&rate, 4, 1, f);
                             std::fwrite (&byteRate, 4, 1, f);
                             std::fwrite (&align, 2, 1, f);
                             std::fwrite (&bits, 2, 1, f);
                             std::fwrite ("data", 1, 4, f);
                             std::fwrite (&bytes, 4, 1, f);
                             std::vector<int16_t> pcmData (std::size_t (frames) * 2);
                             for (std::size_t i = 0; i < frames; ++i)
                             {
                                 pcmData[2 * i] =
                                     int16_t (std::lround (std::clamp (audio.left[i], -1.0f, 1.0f) * 32767.0f));
                                 pcmData[2 * i + 1] =
                                     int16_t (std::lround (std::clamp (audio.right[i], -1.0f, 1.0f) * 32767.0f));
                             }
                             const bool ok = std::fwrite (pcmData.data(), 2, pcmData.size(), f) == pcmData.size();
                             if (std::fclose (f) != 0 || ! ok)
                                 throw Error (temp, "cannot write the WAV data");
                         });
}

} // namespace ictus::synth
