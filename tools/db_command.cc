// `tagfleet db check|repair|backup`: offline inspection, repair and live backup of a fingerprint
// database directory (docs/fingerprint-db.md, "Checking, repairing and backing up").
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "fingerprint_db/db_check.h"
#include "tools/command_registry.h"
#include "tools/json_output.h"

namespace tagfleet::tools {
namespace {

struct DbOptions {
  std::string dir;
  std::string dest;
  bool json = false;
  bool drop_damaged_tail = false;
};

nlohmann::json ToJson(const db::DbCheckReport& r) {
  nlohmann::json files = nlohmann::json::array();
  for (const db::DbFileReport& f : r.files) {
    files.push_back({{"name", f.name},
                     {"kind", f.kind},
                     {"bytes", f.bytes},
                     {"records", f.records},
                     {"problem", f.problem},
                     {"note", f.note}});
  }
  nlohmann::json robots = nlohmann::json::array();
  for (const db::RobotWatermark& w : r.watermarks) {
    robots.push_back({{"robot", w.robot}, {"watermark", w.seq}});
  }
  return {{"opens", r.opens},
          {"open_error", r.open_error},
          {"problems", r.problems()},
          {"files", files},
          {"snapshot_used", r.recovery.snapshot_number},
          {"segments_replayed", r.recovery.segments_replayed},
          {"changes_on_open", r.recovery.warnings},
          {"robots", robots},
          {"tags", r.stats.tags},
          {"inquiries", r.stats.inquiries},
          {"odometry", r.stats.odometry},
          {"combined", r.stats.combined}};
}

void PrintText(const db::DbCheckReport& r) {
  for (const db::DbFileReport& f : r.files) {
    std::string line =
        fmt::format("{:<34} {:<20} {:>12} B {:>9} records", f.name, f.kind, f.bytes, f.records);
    if (!f.problem.empty()) line += "  DAMAGED: " + f.problem;
    if (!f.note.empty()) line += "  (" + f.note + ")";
    fmt::print("{}\n", line);
  }
  if (!r.opens) {
    fmt::print("does not open: {}\n", r.open_error);
  } else {
    fmt::print(
        "opens: {} robot(s), {} tags, {} inquiries, {} odometry samples, {} combined "
        "fingerprints; snapshot {} and {} segment(s) after it\n",
        r.watermarks.size(), r.stats.tags, r.stats.inquiries, r.stats.odometry, r.stats.combined,
        r.recovery.snapshot_number, r.recovery.segments_replayed);
    for (const db::RobotWatermark& w : r.watermarks) {
      fmt::print("  robot {}: every message up to seq {} stored\n", w.robot, w.seq);
    }
    for (const std::string& w : r.recovery.warnings) fmt::print("  {}\n", w);
  }
  fmt::print("{} problem(s)\n", r.problems());
}

int Report(const StatusOr<db::DbCheckReport>& report, bool json, const char* verb) {
  if (!report.ok()) {
    fmt::print(stderr, "db {}: {}\n", verb, report.status().ToString());
    return 1;
  }
  if (json) {
    PrintJson(ToJson(*report));
  } else {
    PrintText(*report);
  }
  return report->problems() == 0 ? 0 : 1;
}

const CommandRegistration kReg("db", [](CLI::App& app) {
  app.description(
      "Check, repair or back up a fingerprint database directory (the mapper's --data-dir/db). "
      "Exit 0: intact; 1: damage found, or the operation failed; 2: usage.");
  app.require_subcommand(1);
  auto opts = std::make_shared<DbOptions>();
  CLI::App* check = app.add_subcommand(
      "check",
      "Read every file and open the store read-only; name each damaged file with offset and "
      "reason, and what an open would change. Changes nothing; safe on a live store.");
  check->add_option("DIR", opts->dir, "database directory")->required();
  check->add_flag("--json", opts->json, "print one JSON object instead of text");
  CLI::App* repair = app.add_subcommand(
      "repair",
      "Make the store open cleanly without losing acknowledged data (as an open would, and set "
      "aside damaged files recovery no longer needs); refuses when that is impossible. The "
      "store must not be open elsewhere.");
  repair->add_option("DIR", opts->dir, "database directory")->required();
  repair->add_flag("--json", opts->json, "print one JSON object instead of text");
  repair->add_flag("--drop-damaged-tail", opts->drop_damaged_tail,
                   "also cut a last log record that was written completely and damaged "
                   "afterwards (it may have been acknowledged: accept losing it)");
  CLI::App* backup = app.add_subcommand(
      "backup",
      "Copy the store into a new directory, consistently also while a mapper writes to it, "
      "then check the copy.");
  backup->add_option("DIR", opts->dir, "database directory")->required();
  backup->add_option("DEST", opts->dest, "new directory for the copy")->required();
  backup->add_flag("--json", opts->json, "print one JSON object instead of text");
  return [opts, check, repair, backup]() -> int {
    if (check->parsed()) return Report(db::CheckDatabase(opts->dir), opts->json, "check");
    if (repair->parsed()) {
      return Report(db::RepairDatabase(opts->dir, {.drop_damaged_tail = opts->drop_damaged_tail}),
                    opts->json, "repair");
    }
    if (backup->parsed()) {
      return Report(db::BackupDatabase(opts->dir, opts->dest), opts->json, "backup");
    }
    return 2;
  };
});

}  // namespace
}  // namespace tagfleet::tools
