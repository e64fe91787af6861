#include "audio/MelKernel.h"

#include "audio/MelSpectrogram.h"
#include "ictus/Error.h"

#include <cmath>

extern "C"
{
#include <libavutil/mem.h>
#include <libavutil/tx.h>
}

namespace ictus::detail
{

namespace
{
/** The periodic Hann window (scipy get_window('hann', 2048, fftbins=True)). */
const std::vector<float>& hannWindow()
{
    static const std::vector<float> window = []
    {
        std::vector<float> w (melspec::nFft);
        for (int n = 0; n < melspec::nFft; ++n)
            w[std::size_t (n)] = float (0.5 - 0.5 * std::cos (2.0 * M_PI * n / melspec::nFft));
        return w;
    }();
    return window;
}

/** The non-zero span [first, last) of each mel filter, for a sparse product. */
struct FilterSpans
{
    std::vector<int> first, last;
};

const FilterSpans& filterSpans()
{
    static const FilterSpans spans = []
    {
        FilterSpans s;
        const auto& fb = slaneyMelFilterbank();
        for (int m = 0; m < layout::melBins; ++m)
        {
            const float* row = fb.data() + std::size_t (m) * melspec::fftBins;
            int a = 0, b = melspec::fftBins;
            while (a < b && row[a] == 0.0f)
                ++a;
            while (b > a && row[b - 1] == 0.0f)
                --b;
            s.first.push_back (a);
            s.last.push_back (b);
        }
        return s;
    }();
    return spans;
}
} // namespace

MelKernel::MelKernel() : power (melspec::fftBins)
{
    const float scale = 1.0f;
    if (av_tx_init (&tx, &txFn, AV_TX_FLOAT_RDFT, 0, melspec::nFft, &scale, 0) < 0)
        throw Error ("mel: av_tx_init (float RDFT 2048) failed");
    input = static_cast<float*> (av_malloc (sizeof (float) * (melspec::nFft + 16)));
    spectrum = static_cast<float*> (av_malloc (sizeof (float) * 2 * (melspec::fftBins + 8)));
    check (input != nullptr && spectrum != nullptr, "mel: out of memory");
}

MelKernel::~MelKernel()
{
    av_tx_uninit (&tx);
    av_free (input);
    av_free (spectrum);
}

void MelKernel::process (const float* frame, float* mel)
{
    const auto& window = hannWindow();
    for (int n = 0; n < melspec::nFft; ++n)
        input[n] = frame[n] * window[std::size_t (n)];
    txFn (tx, spectrum, input, sizeof (float));
    for (int k = 0; k < melspec::fftBins; ++k)
        power[std::size_t (k)] = spectrum[2 * k] * spectrum[2 * k] + spectrum[2 * k + 1] * spectrum[2 * k + 1];
    const auto& fb = slaneyMelFilterbank();
    const auto& spans = filterSpans();
    for (int m = 0; m < layout::melBins; ++m)
    {
        const float* row = fb.data() + std::size_t (m) * melspec::fftBins;
        float sum = 0.0f;
        for (int k = spans.first[std::size_t (m)]; k < spans.last[std::size_t (m)]; ++k)
            sum += row[k] * power[std::size_t (k)];
        mel[m] = sum;
    }
}

LinearTap linearTap (int dx, double scale, int srcFrames)
{
    float fx = float ((dx + 0.5) * scale - 0.5);
    int sx = int (std::floor (fx));
    fx -= float (sx);
    if (sx < 0)
        sx = 0, fx = 0.0f;
    if (sx >= srcFrames - 1)
        sx = srcFrames - 1, fx = 0.0f;
    return { sx, fx };
}

int lastSourceFrameNeeded (int dx, double scale)
{
    const float fx = float ((dx + 0.5) * scale - 0.5);
    return std::max (0, int (std::floor (fx)) + 1);
}

} // namespace ictus::detail
