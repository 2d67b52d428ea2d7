// The library's one options struct (lib/util/options.h, docs/DESIGN.md §errors-and-outputs): what the
// readers see is what was set, and ScopedOptions puts back what was there, so that no test
// leaves its options to the next.
#include <bccvol/util/memory_budget.h>
#include <bccvol/util/options.h>

#include <catch2/catch.hpp>

using namespace bcc;

TEST_CASE("options: the readers follow the struct, and a scope restores what was there", "[options][budget]") {
    const LibraryOptions before = options();
    const std::uint64_t d = default_memory_budget();
    {
        LibraryOptions o;
        o.max_memory = std::uint64_t(5) << 30;
        o.vdb_densify = true;
        const ScopedOptions outer(o);
        CHECK(memory_budget() == std::uint64_t(5) << 30);
        CHECK_FALSE(memory_budget_is_default());
        CHECK(memory_budget_text() == "--max-memory is 5.0 GiB");
        CHECK(options().vdb_densify);
        CHECK_FALSE(options().allow_external_data);
        {
            LibraryOptions inner_o = options();
            inner_o.max_memory = 0;
            inner_o.allow_external_data = true;
            const ScopedOptions inner(inner_o);
            CHECK(memory_budget_is_default());
            CHECK(memory_budget() == d);
            CHECK(options().allow_external_data);
            CHECK(options().vdb_densify);
        }
        CHECK(memory_budget() == std::uint64_t(5) << 30);
        CHECK_FALSE(options().allow_external_data);
    }
    CHECK(options().max_memory == before.max_memory);
    CHECK(options().vdb_densify == before.vdb_densify);
    CHECK(options().allow_external_data == before.allow_external_data);
}
