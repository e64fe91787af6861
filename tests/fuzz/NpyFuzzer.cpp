// Fuzzes the .npy reader (engine/core/Npy): header, shape and data, memory-mapped and read.

#include "FuzzSupport.h"

#include "core/Npy.h"

extern "C" int LLVMFuzzerTestOneInput (const std::uint8_t* data, std::size_t size)
{
    const auto path = ictus::fuzz::writeScratch (data, size, ".npy");
    for (bool memoryMap : { true, false })
        ictus::fuzz::expectSuccessOrRefusal (
            [&]
            {
                const auto array = ictus::readNpy (path, memoryMap);
                const auto floats = array.toFloats();
                if (std::int64_t (floats.size()) != array.numElements())
                    ictus::fuzz::fail ("toFloats gave " + std::to_string (floats.size()) + " values for "
                                       + array.shapeText());
                (void) array.toDoubles();
            });
    ictus::fuzz::expectSuccessOrRefusal ([&] { (void) ictus::readNpyHeader (path); });
    return 0;
}
