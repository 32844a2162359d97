// SharedPreparation (world/detail/shared_preparation.hpp): one preparation, whoever asks first,
// and the same prepared body as preparing the mesh directly.
#include <catch2/catch.hpp>

#include <memory>
#include <thread>
#include <vector>

#include "fem/box_mesh.hpp"
#include "fracture/fem/material.hpp"
#include "fracture/fem/prepared_body.hpp"
#include "fracture/world/detail/shared_preparation.hpp"

namespace {

std::shared_ptr<const fracture::TetMesh<double>> box() {
  auto mesh = std::make_shared<fracture::TetMesh<double>>(fracture::test::box_mesh(6, 4, 3, 0.3, 0.2, 0.15));
  return mesh;
}

}  // namespace

TEST_CASE("A shared preparation runs once, for the first to ask, and gives what prepare_body gives", "[world][preparation]") {
  const auto mesh = box();
  const fracture::Material glass = fracture::materials::glass();
  fracture::TetMesh<double> direct_mesh = *mesh;
  direct_mesh.update_topology();
  const auto direct = fracture::prepare_body(direct_mesh, glass, {});
  REQUIRE(direct.ok());

  SECTION("asked before its task ran: the asker prepares it, the task then does nothing") {
    fracture::detail::SharedPreparation shared(mesh, glass, {});
    double ms = -1;
    const auto first = shared.get(ms);
    REQUIRE(first.ok());
    CHECK(ms >= 0);
    shared.run_if_idle();
    const auto again = shared.get(ms);
    REQUIRE(again.ok());
    CHECK(again.value().get() == first.value().get());  // the same object: prepared once
    CHECK(first.value()->num_tets() == direct->num_tets());
    CHECK(first.value()->mass.mass == direct->mass.mass);
  }
  SECTION("a task and several askers at once: one prepared body for all") {
    fracture::detail::SharedPreparation shared(mesh, glass, {});
    std::vector<const fracture::PreparedBody<double>*> got(4, nullptr);
    std::vector<std::thread> threads;
    threads.emplace_back([&] { shared.run_if_idle(); });
    for (int i = 0; i < 4; ++i)
      threads.emplace_back([&, i] {
        double ms = 0;
        const auto p = shared.get(ms);
        if (p) got[static_cast<size_t>(i)] = p.value().get();
      });
    for (auto& t : threads) t.join();
    for (const auto* p : got) CHECK(p == got[0]);
    REQUIRE(got[0] != nullptr);
    CHECK(got[0]->mass.mass == direct->mass.mass);
  }
}
