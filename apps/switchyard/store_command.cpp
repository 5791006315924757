// switchyard store info|gc FILE: what a result store holds, and pruning what no root reaches.

#include "cli.hpp"

namespace switchyard::cli {

namespace sg = switchyard::graph;

namespace {

struct StoreArgs {
  std::string file;
  bool verify = false;
};

sg::ResultStore open_existing(const std::string& file, sg::ResultStore::Mode mode) {
  try {
    sg::ResultStore::Options o;
    o.mode = mode;
    return sg::ResultStore(file, o);
  } catch (const sg::StoreError& e) {
    throw ExitWith{kBadStore, e.what()};
  }
}

std::string megabytes(std::uint64_t b) { return fmt::format("{:.2f} MB", static_cast<double>(b) / 1e6); }

int run_info(const StoreArgs& a) {
  sg::ResultStore store = open_existing(a.file, sg::ResultStore::Mode::ReadOnly);
  sg::StoreInfo i;
  try {
    i = store.info(a.verify);
  } catch (const sg::StoreError& e) {
    throw ExitWith{kBadStore, e.what()};
  }
  fmt::print("store {}: {} (file and WAL)\n", a.file, megabytes(i.file_bytes));
  fmt::print("modes: {}, settings: {}\n", i.modes, i.settings);
  fmt::print("tubes: {} ({}), pairs: {} ({})\n", i.tubes, megabytes(i.tube_bytes), i.pairs, megabytes(i.pair_bytes));
  fmt::print("roots (the last build of each library file): {}\n", i.roots.size());
  for (const auto& r : i.roots) fmt::print("  {}: {} modes, settings {}, written {}\n", r.label, r.modes, r.settings, r.written);
  fmt::print("unreachable from the roots (gc deletes them): {} tubes, {} pairs, {} modes, {} settings\n", i.unreachable_tubes,
             i.unreachable_pairs, i.unreachable_modes, i.unreachable_settings);
  if (a.verify) fmt::print("verified: SQLite's integrity check and every row checksum pass\n");
  return kOk;
}

int run_gc(const StoreArgs& a) {
  sg::ResultStore store = open_existing(a.file, sg::ResultStore::Mode::ReadWrite);
  sg::GcResult g;
  try {
    g = store.gc();
  } catch (const sg::StoreError& e) {
    throw ExitWith{kBadStore, e.what()};
  }
  fmt::print("store {}: deleted {} tubes, {} pairs, {} modes, {} settings; {} -> {}\n", a.file, g.tubes, g.pairs, g.modes, g.settings,
             megabytes(g.bytes_before), megabytes(g.bytes_after));
  return kOk;
}

}  // namespace

Command add_store_command(CLI::App& app) {
  auto a = std::make_shared<StoreArgs>();
  CLI::App* cmd = app.add_subcommand("store", "report on or prune a result store (graph --store FILE)");
  cmd->require_subcommand(1);
  CLI::App* info = cmd->add_subcommand("info", "counts, sizes and roots of the store");
  info->add_option("file", a->file, "the store (SQLite file)")->required();
  info->add_flag("--verify", a->verify, "also run SQLite's integrity check and verify every row checksum");
  CLI::App* gc = cmd->add_subcommand("gc", "delete the rows no root reaches (docs/graph.md), then compact the file");
  gc->add_option("file", a->file, "the store (SQLite file)")->required();
  return {cmd, [a, info, gc] {
            if (info->parsed()) return run_info(*a);
            if (gc->parsed()) return run_gc(*a);
            return static_cast<int>(kUsage);
          }};
}

}  // namespace switchyard::cli
