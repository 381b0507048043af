#pragma once
// The subcommands of `cotransport`. Each takes the arguments after its name
// and returns the process exit code (see ExitCode in args.h).

#include <string>
#include <vector>

namespace cot::cli {

int run_command(const std::vector<std::string>& args);
int verify_command(const std::vector<std::string>& args);
int site_command(const std::vector<std::string>& args);
int render_command(const std::vector<std::string>& args);
int export_command(const std::vector<std::string>& args);
int campaign_command(const std::vector<std::string>& args);
int campaign_slurm_command(const std::vector<std::string>& args);  // `campaign slurm`

}  // namespace cot::cli
