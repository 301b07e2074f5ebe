// `kirchhoff precision [FILE] --out DIR [--bits LIST] [--repeats N] [--json] [--ladder]`: speed
// against error over working precisions (precision/precision_study.hpp), the shooting baselines,
// the sensitivity to the boundary data, and the hard-case ladder (precision/ladder.hpp).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "commands.hpp"
#include "formats/plot_rods.hpp"
#include "formats/problem_io.hpp"
#include "formats/result_json.hpp"
#include "kirchhoff/errors.hpp"
#include "precision/ladder.hpp"
#include "precision/precision_study.hpp"

namespace kirchhoff::cli {

namespace {

struct PrecisionCommandOptions {
  std::string file;
  std::string out;
  precision::StudyOptions study;
  bool json = false;
  bool no_baselines = false;
  bool ladder = false;
  std::vector<double> ladder_lengths{10, 20, 30, 40, 50, 60, 80, 100};
  bool no_hard_cases = false;
};

/// A number for a CSV cell: %.6g, "nan" for NaN.
std::string cell(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

/// A decimal text (mantissa, optional exponent) cut to 40 significant digits (not rounded).
std::string forty_digits(const std::string& text) {
  const std::size_t e = text.find_first_of("eE");
  const std::string mantissa = text.substr(0, e), exponent = e == std::string::npos ? "" : text.substr(e);
  std::string cut;
  int digits = 0;
  for (char c : mantissa) {
    if (digits >= 40) break;
    cut += c;
    if (c >= '0' && c <= '9' && (digits > 0 || c != '0')) ++digits;
  }
  return cut + exponent;
}

std::ofstream open_csv(const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  return out;
}

/// precision.csv: the closed form at every precision (the contract's columns first).
void write_precision_csv(const std::filesystem::path& path, const std::vector<precision::PrecisionRow>& rows) {
  std::ofstream out = open_csv(path);
  out << "bits,digits_correct,predicted_digits,residual_norm,seconds,evaluations,solved,status,digits_unknowns,"
         "digits_ends,digits_samples\n";
  for (const precision::PrecisionRow& r : rows)
    out << r.bits << ',' << cell(r.digits_correct) << ',' << cell(r.predicted_digits) << ',' << cell(r.residual_norm)
        << ',' << cell(r.seconds) << ',' << r.evaluations << ',' << (r.solved ? 1 : 0) << ',' << r.status << ','
        << cell(r.digits_unknowns) << ',' << cell(r.digits_ends) << ',' << cell(r.digits_samples) << '\n';
}

void write_baselines_csv(const std::filesystem::path& path, const std::vector<precision::PrecisionRow>& rows) {
  std::ofstream out = open_csv(path);
  out << "method,bits,ivp_tolerance,digits_correct,residual_norm,seconds,evaluations,solved,status\n";
  for (const precision::PrecisionRow& r : rows)
    out << r.method << ',' << r.bits << ',' << cell(r.ivp_tolerance) << ',' << cell(r.digits_correct) << ','
        << cell(r.residual_norm) << ',' << cell(r.seconds) << ',' << r.evaluations << ',' << (r.solved ? 1 : 0) << ','
        << r.status << '\n';
}

void write_sensitivity_csv(const std::filesystem::path& path, const precision::StudyResult& result) {
  std::ofstream out = open_csv(path);
  out << "datum,condition,digits_lost\n";
  for (const precision::Sensitivity& s : result.sensitivity)
    out << s.datum << ',' << cell(s.condition) << ',' << cell(s.digits_lost) << '\n';
  out << "observed between precisions,," << cell(result.observed_digits_lost) << '\n';
}

/// work_precision.png: the relative error of the unknowns against seconds, log-log (the error as
/// its log10, -digits, on a linear axis: decade labels of a 300-decade axis would not fit).
void plot_work_precision(const std::filesystem::path& path, const precision::StudyResult& result) {
  std::vector<plot::Curve> curves;
  const auto add = [&](const std::string& method, const std::string& label, int symbol) {
    plot::Curve c;
    c.label = label;
    c.symbol = symbol;
    for (const auto* rows : {&result.closed_form, &result.baselines})
      for (const precision::PrecisionRow& r : *rows)
        if (r.method == method && r.digits_unknowns > 0) {
          c.x.push_back(r.seconds);
          c.y.push_back(-r.digits_unknowns);  // log10 of the relative error
        }
    if (!c.x.empty()) curves.push_back(c);
  };
  add("closed-form", "closed form (53 ... " + std::to_string(result.closed_form.back().bits) + " bits)", 4);
  add("rk8pd", "shooting, rk8pd (tol 1e-6 ... 1e-14)", 9);
  add("taylor", "shooting, Taylor IVP (128 bits and up)", 6);
  plot::PlotOptions options;
  options.title = "work against precision: error of the unknowns against time";
  options.x_label = "seconds (median)";
  options.y_label = "log10 relative error of the unknowns";
  options.equal_aspect = false;
  options.log_x = true;
  plot::plot_curves(curves, options, path.string());
}

nlohmann::ordered_json row_json(const precision::PrecisionRow& r) {
  nlohmann::ordered_json j;
  j["method"] = r.method;
  j["bits"] = r.bits;
  if (r.method == "rk8pd") j["ivp_tolerance"] = r.ivp_tolerance;
  j["status"] = r.status;
  j["solved"] = r.solved;
  j["digits_correct"] = io::rounded_digits(r.digits_correct);
  j["digits_unknowns"] = io::rounded_digits(r.digits_unknowns);
  if (r.method == "closed-form") {
    j["digits_ends"] = io::rounded_digits(r.digits_ends);
    j["digits_samples"] = io::rounded_digits(r.digits_samples);
    j["predicted_digits"] = io::rounded_digits(r.predicted_digits);
  }
  j["residual_norm"] = r.residual_norm;
  j["seconds"] = r.seconds;
  j["evaluations"] = r.evaluations;
  j["unknowns"] = r.unknowns;
  return j;
}

void print_rows(const std::vector<precision::PrecisionRow>& rows) {
  std::printf("  %-12s %6s %8s %9s %9s %10s %11s %6s  %s\n", "method", "bits", "ivp tol", "digits", "predicted",
              "|r|", "seconds", "evals", "status");
  for (const precision::PrecisionRow& r : rows)
    std::printf("  %-12s %6d %8.0e %9.1f %9.1f %10.2e %11.3e %6d  %s%s\n", r.method.c_str(), r.bits,
                r.ivp_tolerance, r.digits_correct, r.predicted_digits, r.residual_norm, r.seconds, r.evaluations,
                r.status.c_str(), r.solved ? "" : " (not solved)");
}

nlohmann::ordered_json run_study_command(const PrecisionCommandOptions& options, const std::filesystem::path& out) {
  const ProblemSpec spec = io::read_problem_file(options.file);
  precision::StudyOptions study = options.study;
  if (options.no_baselines) study.rk8pd_tolerances.clear(), study.taylor_bits.clear();
  const precision::StudyResult result = precision::run_study(spec, study);
  write_precision_csv(out / "precision.csv", result.closed_form);
  write_baselines_csv(out / "baselines.csv", result.baselines);
  write_sensitivity_csv(out / "sensitivity.csv", result);
  plot_work_precision(out / "work_precision.png", result);

  nlohmann::ordered_json j;
  j["file"] = options.file;
  j["reference"] = {{"bits", result.reference.bits},
                    {"unknowns", result.reference.unknowns},
                    {"residual_norm", result.reference.residual_norm},
                    {"seconds", result.reference.seconds}};
  j["closed_form"] = nlohmann::ordered_json::array();
  for (const auto& r : result.closed_form) j["closed_form"].push_back(row_json(r));
  j["baselines"] = nlohmann::ordered_json::array();
  for (const auto& r : result.baselines) j["baselines"].push_back(row_json(r));
  j["sensitivity"] = nlohmann::ordered_json::array();
  for (const auto& s : result.sensitivity)
    j["sensitivity"].push_back({{"datum", s.datum}, {"condition", s.condition}, {"digits_lost", io::rounded_digits(s.digits_lost)}});
  j["observed_digits_lost"] = io::rounded_digits(result.observed_digits_lost);
  j["closed_form_seconds"] = result.closed_form_seconds;
  j["total_seconds"] = result.total_seconds;
  if (!options.json) {
    std::printf("%s: reference at %d bits (%.3g s)\n", options.file.c_str(), result.reference.bits,
                result.reference.seconds);
    print_rows(result.closed_form);
    print_rows(result.baselines);
    std::printf("  sensitivity of the unknowns (digits lost): ");
    for (const auto& s : result.sensitivity) std::printf("%s %.1f  ", s.datum.c_str(), s.digits_lost);
    std::printf("\n  observed between precisions: %.1f digits lost\n", result.observed_digits_lost);
    std::printf("  closed-form rows %.3g s, whole study %.3g s; wrote %s/{precision.csv, baselines.csv, "
                "sensitivity.csv, work_precision.png}\n",
                result.closed_form_seconds, result.total_seconds, out.string().c_str());
  }
  return j;
}

nlohmann::ordered_json run_ladder_command(const PrecisionCommandOptions& options, const std::filesystem::path& out) {
  std::vector<precision::HardCase> cases = precision::paper_branch(options.ladder_lengths);
  if (!options.no_hard_cases)
    for (precision::HardCase& c : precision::other_hard_cases()) cases.push_back(std::move(c));
  std::ofstream rows_csv = open_csv(out / "ladder.csv");
  rows_csv << "case,L,bits,solved,status,digits_correct,predicted_digits,digits_unknowns,digits_ends,digits_samples,"
              "residual_norm,seconds,evaluations\n";
  std::ofstream cases_csv = open_csv(out / "ladder_cases.csv");
  cases_csv << "case,L,one_minus_m,sigma_max,sigma_min,bits_for_15_digits,extrapolated_bits_for_15,reference_bits,"
               "root,double\n";
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  if (!options.json)
    std::printf("%-22s %5s %10s %10s %10s %8s %8s  %s\n", "case", "L", "1 - m", "sigma_max", "sigma_min", "bits15",
                "extrap.", "double");
  for (const precision::HardCase& c : cases) {
    const precision::CaseReport report = precision::run_case(c, options.study.bits, options.study.samples,
                                                             options.study.repeats);
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    for (const precision::PrecisionRow& r : report.rows) {
      rows_csv << report.name << ',' << cell(report.length) << ',' << r.bits << ',' << (r.solved ? 1 : 0) << ','
               << r.status << ',' << cell(r.digits_correct) << ',' << cell(r.predicted_digits) << ','
               << cell(r.digits_unknowns) << ',' << cell(r.digits_ends) << ',' << cell(r.digits_samples) << ','
               << cell(r.residual_norm) << ',' << cell(r.seconds) << ',' << r.evaluations << '\n';
      rows.push_back(row_json(r));
    }
    const double sigma_max = report.singular_values.empty() ? NAN : report.singular_values.front();
    const double sigma_min = report.singular_values.empty() ? NAN : report.singular_values.back();
    std::string root;  // 40 significant digits of each unknown
    for (const std::string& u : report.reference.unknowns) root += (root.empty() ? "" : " ") + forty_digits(u);
    cases_csv << report.name << ',' << cell(report.length) << ',' << cell(report.one_minus_m) << ','
              << cell(sigma_max) << ',' << cell(sigma_min) << ',' << report.bits_for_15_digits << ','
              << cell(report.extrapolated_bits_for_15) << ',' << report.reference.bits << ',' << root << ",\""
              << report.double_verdict << "\"\n";
    j.push_back({{"case", report.name},
                 {"description", report.description},
                 {"L", report.length},
                 {"one_minus_m", report.one_minus_m},
                 {"singular_values", report.singular_values},
                 {"bits_for_15_digits", report.bits_for_15_digits},
                 {"extrapolated_bits_for_15", report.extrapolated_bits_for_15},
                 {"reference_bits", report.reference.bits},
                 {"root", report.reference.unknowns},
                 {"double", report.double_verdict},
                 {"rows", rows}});
    if (!options.json) {
      std::printf("%-22s %5g %10.3e %10.3e %10.3e %8d %8.0f  %s\n", report.name.c_str(), report.length,
                  report.one_minus_m, sigma_max, sigma_min, report.bits_for_15_digits,
                  report.extrapolated_bits_for_15, report.double_verdict.c_str());
      for (const precision::PrecisionRow& r : report.rows)
        std::printf("    %5d bits: %5.1f digits (predicted %5.1f), |r| = %.2e, %.3g s%s\n", r.bits, r.digits_correct,
                    r.predicted_digits, r.residual_norm, r.seconds, r.solved ? "" : ", not solved");
      std::fflush(stdout);
    }
  }
  if (!options.json) std::printf("wrote %s/{ladder.csv, ladder_cases.csv}\n", out.string().c_str());
  return j;
}

int run_precision(const PrecisionCommandOptions& options) {
  for (int bits : options.study.bits) io::check_precision_bits(bits, "--bits");
  for (int bits : options.study.taylor_bits) io::check_precision_bits(bits, "--taylor-bits");
  if (options.study.bits.empty()) throw InvalidInput("--bits", "needs at least one precision");
  if (options.study.repeats < 1) throw InvalidInput("--repeats", "must be >= 1");
  if (options.study.samples < 1) throw InvalidInput("--samples", "must be >= 1");
  for (double t : options.study.rk8pd_tolerances)
    if (!(t > 0 && t < 1)) throw InvalidInput("--rk8pd-tolerances", "each must be in (0, 1)");
  for (double L : options.ladder_lengths)
    if (!(L > 0 && L <= 1000)) throw InvalidInput("--ladder-lengths", "each must be in (0, 1000]");
  if (options.file.empty() && !options.ladder) throw InvalidInput("FILE", "is required (or --ladder)");
  const std::filesystem::path out(options.out);
  std::error_code error;
  std::filesystem::create_directories(out, error);
  if (error || !std::filesystem::is_directory(out)) throw InvalidInput("--out", "cannot create directory " + options.out);

  nlohmann::ordered_json document;
  document["status"] = "ok";
  if (!options.file.empty()) document["study"] = run_study_command(options, out);
  if (options.ladder) document["ladder"] = run_ladder_command(options, out);
  if (options.json) io::print_json(std::cout, document);
  return kExitSuccess;
}

}  // namespace

Command add_precision_command(CLI::App& app) {
  auto options = std::make_shared<PrecisionCommandOptions>();
  CLI::App* command = app.add_subcommand("precision", "speed against error over working precisions");
  command->add_option("FILE", options->file, "problem file (JSON); optional with --ladder");
  command->add_option("--out", options->out, "directory for precision.csv, work_precision.png, ...")->required();
  command->add_option("--bits", options->study.bits, "working precisions in bits (default 53,64,113,128,256,512,1024)")
      ->delimiter(',');
  command->add_option("--repeats", options->study.repeats, "timings are the median of N runs (default 3)");
  command->add_option("--samples", options->study.samples, "shape samples: N + 1 equally spaced points (default 20)");
  command->add_option("--rk8pd-tolerances", options->study.rk8pd_tolerances,
                      "tolerances of the rk8pd shooting baseline (default 1e-6,1e-8,1e-10,1e-12,1e-14)")
      ->delimiter(',');
  command->add_option("--taylor-bits", options->study.taylor_bits,
                      "precisions of the Taylor-IVP shooting baseline (default 128,256; 512 takes ~45 s at L = 10)")
      ->delimiter(',');
  command->add_flag("--no-baselines", options->no_baselines, "skip both shooting baselines");
  command->add_flag("--ladder", options->ladder, "run the hard-case ladder (ladder.csv, ladder_cases.csv)");
  command->add_option("--ladder-lengths", options->ladder_lengths,
                      "lengths of the paper's branch on the ladder (default 10,20,30,40,50,60,80,100)")
      ->delimiter(',');
  command->add_flag("--no-hard-cases", options->no_hard_cases, "the ladder without DESIGN.md's other hard cases");
  add_json_flag(*command, options->json);
  return {command, [options] { return run_reporting_errors(options->json, [&] { return run_precision(*options); }); }};
}

}  // namespace kirchhoff::cli
