#include "models/ConfigJson.h"

#include "models/Contrastive.h"

#include <gtest/gtest.h>

using namespace ictus;
using nlohmann::json;

TEST (ConfigJson, WholeNumbersOfEveryJsonKindAreReadWhenTheTypeHoldsThem)
{
    EXPECT_EQ (wholeNumber<int> (json (-7), "x"), -7);
    EXPECT_EQ (wholeNumber<int> (json (12.0), "x"), 12);
    EXPECT_EQ (wholeNumber<std::uint64_t> (json (std::uint64_t (18446744073709551615ull)), "x"),
               18446744073709551615ull);
    EXPECT_EQ (wholeNumber<std::int64_t> (json (-9007199254740992.0), "x"), -9007199254740992LL);
    EXPECT_EQ (wholeNumber<std::size_t> (json (3), "x"), 3u);
    EXPECT_EQ (wholeNumber<int> (json (2147483647), "x"), 2147483647);
}

TEST (ConfigJson, ValuesOutsideTheTypeFractionsAndNonNumbersAreRefusedWithTheirName)
{
    // Each of these was undefined behaviour through nlohmann's own conversion (the float ones) or wrapped silently.
    // (value, whether int refuses it too: -1 is an int but no uint64)
    const std::vector<std::pair<json, bool>> bad { { json (-39.98), true },      { json (-1), false },
                                                   { json (1.5), true },         { json (1.8e25), true },
                                                   { json ("3"), true },         { json (nullptr), true },
                                                   { json::array ({ 1 }), true } };
    for (const auto& [value, intRefusesToo] : bad)
    {
        EXPECT_THROW ((void) wholeNumber<std::uint64_t> (value, "seed"), Error) << value.dump();
        if (intRefusesToo)
        {
            EXPECT_THROW ((void) wholeNumber<int> (value, "seed"), Error) << value.dump();
        }
    }
    EXPECT_THROW ((void) wholeNumber<int> (json (2147483648LL), "x"), Error);
    EXPECT_THROW ((void) wholeNumber<int> (json (2147483648.0), "x"), Error);
    EXPECT_THROW ((void) wholeNumber<std::int64_t> (json (std::uint64_t (9223372036854775808ull)), "x"), Error);
    EXPECT_THROW ((void) wholeNumber<std::uint64_t> (json (18446744073709551616.0), "x"), Error);
    try
    {
        (void) wholeNumber<int> (json (0.5), "beat net config: layers");
        FAIL();
    }
    catch (const Error& e)
    {
        EXPECT_NE (std::string (e.what()).find ("layers must be a whole number"), std::string::npos) << e.what();
    }
}

TEST (ConfigJson, ARecipeWithAFractionalNegativeSeedIsRefused)
{
    // The input tests/fuzz found (ModelConfigFuzzer; corpus regression-negative-float-seed.json).
    const auto recipe = json::parse (R"({"be":10,"clip_secoc_sy":5,"seed":-39.980638,"shuffle":false})");
    EXPECT_THROW ((void) ContrastiveRecipe::fromJson (recipe), Error);
    auto good = ContrastiveRecipe().toJson();
    good["seed"] = 42;
    EXPECT_EQ (ContrastiveRecipe::fromJson (good).seed, 42u);
}
