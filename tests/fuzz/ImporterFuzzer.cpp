// Fuzzes the importer of the authors' files end to end (models/Importer): recognising the kind, normalising the keys
// (module. prefixes, weight norm folded), loading into our M2S-Net or M2S-GAN and converting to an Ictus checkpoint.

#include "FuzzSupport.h"

#include "models/Importer.h"

#include <cstdio>

extern "C" int LLVMFuzzerTestOneInput (const std::uint8_t* data, std::size_t size)
{
    const auto path = ictus::fuzz::writeScratch (data, size, ".pt");
    const auto out = ictus::fuzz::scratchPath (".converted.ictus");
    ictus::fuzz::expectSuccessOrRefusal (
        [&]
        {
            const auto archive = ictus::readTorchArchive (path);
            (void) ictus::normaliseReferenceKeys (archive.tensors);
            switch (ictus::detectReferenceKind (archive))
            {
                case ictus::ReferenceKind::m2snet:
                    (void) ictus::importM2SNet (path);
                    break;
                case ictus::ReferenceKind::m2sgan:
                    (void) ictus::importM2SGan (path);
                    break;
                default:
                    break;
            }
        });
    ictus::fuzz::expectSuccessOrRefusal ([&] { ictus::convertReferenceCheckpoint (path, out); });
    std::remove (out.c_str());
    return 0;
}
