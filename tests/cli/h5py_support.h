// Reading an HDF5 file independently of wheeltrack: Debian's h5py (/usr/bin/python3; the python3
// on PATH has no h5py) dumps every group, dataset and attribute as JSON, read back into plain
// structs. Python's float repr round-trips, so the values arrive bit for bit.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/cli_test_support.h"

namespace wt::h5py_test {

namespace fs = std::filesystem;

inline constexpr const char* kDebianPython = "/usr/bin/python3";

// The dump: root attributes, then per group (h5py's order) its attributes and datasets with
// dtype, shape, chunking, filters, the `unit` attribute and the values (NaN as null).
inline constexpr const char* kDumpScript = R"(import json, sys
import h5py, numpy as np

def plain(v):
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, np.generic):
        return v.item()
    return v

def dataset(d):
    values = d[()].tolist()
    return {'name': d.name.split('/')[-1], 'dtype': str(d.dtype), 'shape': list(d.shape),
            'chunks': list(d.chunks) if d.chunks else None, 'compression': d.compression,
            'compression_opts': d.compression_opts, 'shuffle': bool(d.shuffle),
            'attrs': {k: plain(v) for k, v in d.attrs.items()},
            'values': [None if x != x else x for x in values]}

with h5py.File(sys.argv[1], 'r') as f:
    out = {'attrs': {k: plain(v) for k, v in f.attrs.items()}, 'groups': []}
    for name, g in f.items():
        out['groups'].append({'name': name, 'attrs': {k: plain(v) for k, v in g.attrs.items()},
                              'datasets': [dataset(d) for d in g.values()]})
json.dump(out, sys.stdout)
)";

struct Dataset {
  std::string name, dtype, unit, compression;
  std::vector<long> shape;
  long chunk_rows = 0;  // 0: contiguous
  int compression_level = 0;
  bool shuffle = false;
  std::vector<double> values;
};

struct Group {
  std::string name;
  std::vector<Dataset> datasets;  // h5py's order (by name)
  const Dataset* Find(const std::string& dataset) const {
    for (const Dataset& d : datasets)
      if (d.name == dataset) return &d;
    return nullptr;
  }
};

struct File {
  nlohmann::json attrs;
  std::vector<Group> groups;
  const Group* Find(const std::string& group) const {
    for (const Group& g : groups)
      if (g.name == group) return &g;
    return nullptr;
  }
};

// Runs `script` (Python source) with `args` under Debian's python3, writing it into `work_dir`;
// returns stdout, failing the test on a non-zero exit.
inline std::string RunPython(const std::string& script, const std::vector<std::string>& args,
                             const fs::path& work_dir) {
  const fs::path source = work_dir / "h5py_script.py", out = work_dir / "h5py_out.txt",
                 err = work_dir / "h5py_err.txt";
  cli_test::WriteFile(source, script);
  std::string command = std::string(kDebianPython) + " " + cli_test::ShellQuote(source.string());
  for (const std::string& arg : args) command += " " + cli_test::ShellQuote(arg);
  command += " >" + cli_test::ShellQuote(out.string()) + " 2>" + cli_test::ShellQuote(err.string());
  const int status = std::system(command.c_str());
  const std::string text = cli_test::ReadFile(out);
  EXPECT_EQ(status, 0) << "python failed: " << cli_test::ReadFile(err);
  fs::remove(source);
  fs::remove(out);
  fs::remove(err);
  return text;
}

// `file` as h5py sees it.
inline File ReadWithH5py(const fs::path& file, const fs::path& work_dir) {
  const nlohmann::json json =
      nlohmann::json::parse(RunPython(kDumpScript, {file.string()}, work_dir));
  File out;
  out.attrs = json["attrs"];
  for (const nlohmann::json& g : json["groups"]) {
    Group group;
    group.name = g["name"];
    for (const nlohmann::json& d : g["datasets"]) {
      Dataset ds;
      ds.name = d["name"];
      ds.dtype = d["dtype"];
      ds.shape = d["shape"].get<std::vector<long>>();
      if (!d["chunks"].is_null()) ds.chunk_rows = d["chunks"][0].get<long>();
      if (!d["compression"].is_null()) ds.compression = d["compression"];
      if (d["compression_opts"].is_number()) ds.compression_level = d["compression_opts"];
      ds.shuffle = d["shuffle"];
      if (d["attrs"].contains("unit")) ds.unit = d["attrs"]["unit"];
      for (const nlohmann::json& v : d["values"])
        ds.values.push_back(v.is_null() ? std::nan("") : v.get<double>());
      group.datasets.push_back(std::move(ds));
    }
    out.groups.push_back(std::move(group));
  }
  return out;
}

}  // namespace wt::h5py_test
