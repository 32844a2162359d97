#pragma once
// SharedPreparation: a piece's preparation (meshing topology, factorization) that whoever needs it
// first runs: a worker task started right after the piece's swap (so a large piece hit again does
// not make its impact's insertion wait for a factorization), or the impact's own pipeline if it
// gets there before that task has started. Either way the same pure function of the piece's mesh
// runs once, so the pieces do not depend on which thread ran it, nor when; and no worker ever
// waits for a task queued behind it (a job system may run tasks in any order).

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>

#include "fracture/detail/timing.hpp"
#include "fracture/fem/material.hpp"
#include "fracture/fem/prepared_body.hpp"
#include "fracture/mesh/tet_mesh.hpp"
#include "fracture/result.hpp"

namespace fracture::detail {

class SharedPreparation {
 public:
  SharedPreparation(std::shared_ptr<const TetMesh<double>> mesh, const Material& material, const PrepareSettings& settings)
      : mesh_(std::move(mesh)), material_(material), settings_(settings) {}

  /// Runs the preparation unless it has started; returns at once (the worker task).
  void run_if_idle() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (state_ != State::Idle) return;
      state_ = State::Running;
    }
    run();
  }

  /// The prepared body: runs it here if nobody has started it, else waits for it. `ms` receives
  /// the time this call took (m).
  Result<std::shared_ptr<PreparedBody<double>>> get(double& ms) {
    const auto t0 = std::chrono::steady_clock::now();
    bool mine = false;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (state_ == State::Idle) {
        state_ = State::Running;
        mine = true;
      } else {
        done_.wait(lock, [this] { return state_ == State::Done; });
      }
    }
    if (mine) run();
    ms = elapsed_ms(t0);
    std::lock_guard<std::mutex> lock(mutex_);
    return *result_;
  }

 private:
  enum class State { Idle, Running, Done };

  void run() {
    Result<std::shared_ptr<PreparedBody<double>>> out = Error{ErrorCode::InternalError, "not run"};
    try {
      TetMesh<double> mesh = *mesh_;
      mesh.update_topology();
      Result<PreparedBody<double>> p = prepare_body(mesh, material_, settings_);
      if (p)
        out = std::make_shared<PreparedBody<double>>(std::move(p.value()));
      else
        out = p.error();
    } catch (const std::exception& e) {
      out = Error{ErrorCode::InternalError, std::string("preparation: ") + e.what()};
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      result_ = std::move(out);
      state_ = State::Done;
    }
    done_.notify_all();
  }

  std::shared_ptr<const TetMesh<double>> mesh_;
  Material material_;
  PrepareSettings settings_;
  std::mutex mutex_;
  std::condition_variable done_;
  State state_ = State::Idle;
  std::optional<Result<std::shared_ptr<PreparedBody<double>>>> result_;
};

}  // namespace fracture::detail
