#pragma once
// GL tests make their context inside the test case (discovery runs the binary without
// one) and, when none can be made, say why and skip rather than pass.
#include <bccvol/gl/context.h>
#include <bccvol/util/error.h>

#include <catch2/catch.hpp>

#include <functional>
#include <memory>

namespace bcc::test {

// Runs body with a fresh context from `backend`; without one, WARNs why and returns false.
inline bool with_context(GlBackend backend, const std::function<void(const GlInfo&)>& body) {
    std::unique_ptr<GlContext> c;
    try {
        c = std::make_unique<GlContext>(create_context(backend));
    } catch (const Error& e) {
        WARN("skipped on --gl " << to_string(backend) << ": " << e.what());
        return false;
    }
    INFO("--gl " << to_string(backend) << ": " << c->info().renderer << " via " << c->info().path);
    body(c->info());
    return true;
}

}  // namespace bcc::test
