// Fuzzes the reader of PyTorch zip files (models/TorchArchive and its unpickler, models/Pickle): the zip directory
// (libtorch's PyTorchStreamReader), data.pkl's opcodes, the storages and the tensors made from them.

#include "FuzzSupport.h"

#include "models/TorchArchive.h"

extern "C" int LLVMFuzzerTestOneInput (const std::uint8_t* data, std::size_t size)
{
    const auto path = ictus::fuzz::writeScratch (data, size, ".pt");
    ictus::fuzz::expectSuccessOrRefusal (
        [&]
        {
            const auto archive = ictus::readTorchArchive (path);
            for (const auto& [key, tensor] : archive.tensors)
                if (tensor.defined() && tensor.numel() > 0)
                    (void) tensor.sum().item<double>(); // touches every element of every tensor it made
        });
    return 0;
}
