#include "campaign/jobs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <ostream>

#include "core/error.hpp"
#include "core/io.hpp"

namespace vp {

namespace fs = std::filesystem;

namespace {

struct JobPaths {
  std::string self, campaign, out;
};

void write_job_lines(const CompareOptions& opt, const JobPaths& p, const std::vector<Run>& pending) {
  write_file_atomic(opt.emit_jobs, [&](std::ostream& o) {
    for (const auto& r : pending)
      o << shell_word(p.self) << " compare " << shell_word(p.campaign) << " -o " << shell_word(p.out) << " --run "
        << r.id << (opt.reproducible ? " --reproducible" : "") << " -q\n";
  });
}

void write_slurm_array(const Campaign& c, const CompareOptions& opt, const JobPaths& p,
                       const std::vector<Run>& pending) {
  double longest = 0;
  for (const auto& r : pending) longest = std::max(longest, kill_after_s(c, r));
  const double minutes = std::ceil((longest + 120) / 60.0);
  write_file_atomic(opt.emit_slurm, [&](std::ostream& o) {
    o << "#!/bin/bash\n# vpbench campaign " << shell_word(c.name) << ": " << pending.size()
      << " runs as a Slurm job array. Submit with: sbatch " << shell_word(opt.emit_slurm) << "\n"
      << "# then: vpbench merge " << shell_word(p.out) << " -o " << shell_word(p.out + "/results.jsonl") << "\n"
      << "#SBATCH --job-name=vpbench-" << c.name << "\n#SBATCH --array=0-" << (pending.empty() ? 0 : pending.size() - 1)
      << "\n#SBATCH --cpus-per-task=1\n#SBATCH --time=" << static_cast<long>(minutes)
      << "\n#SBATCH --mem=" << static_cast<long>(c.memory_limit_mb.value_or(4096) + 512)
      << "M\n#SBATCH --output=" << shell_word(p.out + "/logs/slurm-%A_%a.out") << "\nset -euo pipefail\nRUNS=(";
    for (const auto& r : pending) o << "\n  " << r.id;
    o << "\n)\nexec " << shell_word(p.self) << " compare " << shell_word(p.campaign) << " -o " << shell_word(p.out)
      << " --run \"${RUNS[$SLURM_ARRAY_TASK_ID]}\"" << (opt.reproducible ? " --reproducible" : "") << " -q\n";
  });
  fs::permissions(opt.emit_slurm, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
}

}  // namespace

void emit_jobs(const Campaign& c, const CompareOptions& opt, const std::vector<Run>& pending) {
  const JobPaths p{fs::absolute(opt.self_exe).string(), fs::absolute(c.path).string(),
                   fs::absolute(opt.output_dir).string()};
  // Every substitution is quoted; paths holding control characters are refused.
  refuse_control_characters({&p.self, &p.campaign, &p.out, &opt.emit_slurm, &opt.emit_jobs});
  if (!opt.emit_jobs.empty()) write_job_lines(opt, p, pending);
  if (!opt.emit_slurm.empty()) write_slurm_array(c, opt, p, pending);
  if (!opt.quiet)
    fmt::print(stderr, "compare: wrote {} job(s){}{}; afterwards: vpbench merge {} -o {}/results.jsonl\n",
               pending.size(), opt.emit_jobs.empty() ? "" : " to " + opt.emit_jobs,
               opt.emit_slurm.empty() ? "" : " and the Slurm array " + opt.emit_slurm, p.out, p.out);
}

}  // namespace vp
