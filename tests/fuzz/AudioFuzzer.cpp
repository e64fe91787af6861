// Fuzzes the audio path from bytes to mel (engine/audio): FFmpeg's probing and decoding of whatever the bytes are,
// our decoder around it (whole-file and block by block), the mix to mono, the resampling and the mel spectrogram.

#include "FuzzSupport.h"

#include "audio/AudioDecoder.h"
#include "audio/MelSpectrogram.h"

#include <cmath>

extern "C" int LLVMFuzzerTestOneInput (const std::uint8_t* data, std::size_t size)
{
    const auto path = ictus::fuzz::writeScratch (data, size, ".audio");
    ictus::fuzz::expectSuccessOrRefusal (
        [&]
        {
            const auto mono = ictus::decodeMono (path);
            if (mono.sampleRate <= 0 || mono.samples.empty())
                ictus::fuzz::fail ("decodeMono accepted audio with rate " + std::to_string (mono.sampleRate) + " and "
                                   + std::to_string (mono.samples.size()) + " samples");
            if (mono.seconds() < 30.0) // longer: the mel of a few seconds reaches every line a long one does
                (void) ictus::melFromSamples (mono.samples, mono.sampleRate);
        });
    ictus::fuzz::expectSuccessOrRefusal (
        [&]
        {
            ictus::AudioReader reader (path);
            std::vector<float> block;
            for (int blocks = 0; blocks < 4096 && reader.read (block); ++blocks)
                if (block.size() % std::size_t (reader.channels()) != 0)
                    ictus::fuzz::fail ("a block that is not whole frames");
        });
    return 0;
}
