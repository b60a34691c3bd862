#include "graph/frame_graph.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>
#include <unordered_set>

namespace atl::graph {
namespace {

std::string describe(const PassInfo &pass) {
    std::string s = "pass '" + pass.name + "'";
    if (!pass.owner.empty()) s += " (plugin '" + pass.owner + "')";
    return s;
}

// A name listed twice in reads or writes is one use.
std::vector<std::string> unique(const std::vector<std::string> &names) {
    std::vector<std::string> out;
    for (const auto &n : names)
        if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
    return out;
}

bool contains(const std::vector<std::string> &names, const std::string &name) {
    return std::find(names.begin(), names.end(), name) != names.end();
}

// Who touches one resource, in the order the versions are produced.
struct Usage {
    std::vector<size_t> creators;  // more than one is an error
    std::vector<size_t> modifiers; // sorted by (order, index) once collected
    std::vector<size_t> readers;   // read-only
    std::vector<size_t> writers() const {
        std::vector<size_t> w(creators.begin(), creators.end());
        w.insert(w.end(), modifiers.begin(), modifiers.end());
        return w;
    }
};

class Dag {
public:
    explicit Dag(size_t n) : succ_(n), pred_(n) {}

    void add(size_t from, size_t to, std::string why) {
        if (from == to || !succ_[from].insert(to).second) return;
        pred_[to].insert(from);
        why_[{from, to}] = std::move(why);
    }

    bool reaches(size_t from, size_t to) const {
        std::vector<bool> seen(succ_.size());
        std::vector<size_t> stack{from};
        while (!stack.empty()) {
            size_t v = stack.back();
            stack.pop_back();
            if (v == to) return true;
            if (seen[v]) continue;
            seen[v] = true;
            stack.insert(stack.end(), succ_[v].begin(), succ_[v].end());
        }
        return false;
    }

    // Kahn's algorithm; the lowest ready registration index goes first so the order is stable.
    std::vector<size_t> sort(const std::vector<PassInfo> &passes) const {
        std::vector<size_t> indegree(pred_.size());
        std::set<size_t> ready;
        for (size_t v = 0; v < pred_.size(); ++v)
            if ((indegree[v] = pred_[v].size()) == 0) ready.insert(v);
        std::vector<size_t> order;
        while (!ready.empty()) {
            size_t v = *ready.begin();
            ready.erase(ready.begin());
            order.push_back(v);
            for (size_t s : succ_[v])
                if (--indegree[s] == 0) ready.insert(s);
        }
        if (order.size() != pred_.size()) throw GraphError(cycle_message(passes, indegree));
        return order;
    }

private:
    // Every pass Kahn left over has a left-over predecessor, so walking predecessors from one
    // must come back to a pass already seen: that loop is a cycle.
    std::string cycle_message(const std::vector<PassInfo> &passes, const std::vector<size_t> &indegree) const {
        size_t v = 0;
        while (indegree[v] == 0) ++v;
        std::vector<size_t> walk;
        std::vector<bool> seen(pred_.size());
        while (!seen[v]) {
            seen[v] = true;
            walk.push_back(v);
            v = *std::find_if(pred_[v].begin(), pred_[v].end(), [&](size_t p) { return indegree[p] != 0; });
        }
        std::vector<size_t> cycle(std::find(walk.begin(), walk.end(), v), walk.end());
        std::reverse(cycle.begin(), cycle.end());
        std::rotate(cycle.begin(), std::min_element(cycle.begin(), cycle.end()), cycle.end());
        std::string path, reasons;
        for (size_t i = 0; i < cycle.size(); ++i) {
            size_t from = cycle[i], to = cycle[(i + 1) % cycle.size()];
            path += passes[from].name + " -> ";
            reasons += (i ? "; " : "") + why_.at({from, to});
        }
        return "cycle: " + path + passes[cycle.front()].name + " (" + reasons +
               "); break it by making one of these passes write a different resource";
    }

    std::vector<std::set<size_t>> succ_, pred_;
    std::map<std::pair<size_t, size_t>, std::string> why_;
};

std::string edge_reason(const std::vector<PassInfo> &passes, size_t from, size_t to, const std::string &resource) {
    return "'" + passes[from].name + "' writes '" + resource + "' read by '" + passes[to].name + "'";
}

} // namespace

namespace {
CompiledGraph compile_resolved(const std::vector<PassInfo> &passes, const std::vector<ResourceInfo> &resources,
                               const std::vector<std::string> &outputs);
} // namespace

CompiledGraph compile(const std::vector<PassInfo> &passes, const std::vector<ResourceInfo> &resources,
                      const std::vector<std::string> &outputs) {
    std::unordered_set<std::string> written;
    for (const auto &p : passes) written.insert(p.writes.begin(), p.writes.end());
    std::vector<PassInfo> resolved = passes;
    for (auto &p : resolved) {
        for (const auto &name : p.optional_reads)
            if (written.count(name) && !contains(p.reads, name)) p.reads.push_back(name);
        p.optional_reads.clear();
    }
    return compile_resolved(resolved, resources, outputs);
}

namespace {
CompiledGraph compile_resolved(const std::vector<PassInfo> &passes, const std::vector<ResourceInfo> &resources,
                               const std::vector<std::string> &outputs) {
    std::unordered_map<std::string, size_t> by_name;
    for (size_t i = 0; i < passes.size(); ++i) {
        auto [it, fresh] = by_name.emplace(passes[i].name, i);
        if (!fresh)
            throw GraphError("pass name '" + passes[i].name + "' is registered twice, by " +
                             describe(passes[it->second]) + " and " + describe(passes[i]) +
                             "; pass names must be unique, rename one of them");
    }

    std::set<std::string> known{"scene.color", "scene.depth"};
    std::unordered_set<std::string> persistent;
    for (const auto &r : resources) {
        known.insert(r.name);
        if (r.persistent) persistent.insert(r.name);
    }
    auto check_known = [&](const std::string &name, const std::string &user) {
        if (known.count(name)) return;
        std::string list;
        for (const auto &k : known) list += (list.empty() ? "" : ", ") + k;
        throw GraphError("unknown resource '" + name + "' used by " + user +
                         "; declare it with add_resource (known resources: " + list + ")");
    };

    std::vector<std::vector<std::string>> reads(passes.size()), writes(passes.size());
    std::map<std::string, Usage> usage; // ordered so later checks report deterministically
    for (size_t i = 0; i < passes.size(); ++i) {
        reads[i] = unique(passes[i].reads);
        writes[i] = unique(passes[i].writes);
        for (const auto &r : reads[i]) {
            check_known(r, describe(passes[i]));
            if (!contains(writes[i], r)) usage[r].readers.push_back(i);
        }
        for (const auto &w : writes[i]) {
            check_known(w, describe(passes[i]));
            auto &u = usage[w];
            (contains(reads[i], w) ? u.modifiers : u.creators).push_back(i);
        }
    }

    for (auto &[name, u] : usage) {
        if (u.creators.size() > 1)
            throw GraphError("resource '" + name + "' is created (written without being read) by both " +
                             describe(passes[u.creators[0]]) + " and " + describe(passes[u.creators[1]]) +
                             "; only one pass may create a resource: let the other also read it to "
                             "modify it, or have it write a different resource");
    }

    for (const auto &o : outputs)
        if (!usage.count(o) || usage[o].writers().empty())
            throw GraphError("output '" + o + "' is not written by any pass; add a pass that writes '" + o +
                             "' or remove it from the outputs");

    // What data alone demands: a creator before its modifiers, every writer before a read-only
    // reader. A pass that only reads scene.depth therefore follows every pass that writes it,
    // whatever the order numbers say: that is how a blended surface runs after opaque geometry.
    Dag dag(passes.size());
    for (const auto &[name, u] : usage) {
        for (size_t c : u.creators)
            for (size_t m : u.modifiers) dag.add(c, m, edge_reason(passes, c, m, name));
        if (persistent.count(name)) continue; // its readers may see last frame's version
        for (size_t w : u.writers())
            for (size_t r : u.readers) dag.add(w, r, edge_reason(passes, w, r, name));
    }
    // The modifiers of one resource run in a chain: by `order`, then registration, except where
    // the graph already puts one after another. Each chain joins the graph before the next is
    // ordered, so chains of different resources never contradict each other, and a chain that
    // follows reachability cannot close a cycle.
    for (auto &[name, u] : usage) {
        std::vector<size_t> left = u.modifiers, chain;
        while (!left.empty()) {
            auto free = [&](size_t m) {
                return std::none_of(left.begin(), left.end(), [&](size_t o) { return o != m && dag.reaches(o, m); });
            };
            size_t best = left.size();
            for (size_t i = 0; i < left.size(); ++i)
                if (free(left[i]) && (best == left.size() || passes[left[i]].order < passes[left[best]].order))
                    best = i;
            if (best == left.size()) break; // only with a cycle already in the graph: sort() names it
            chain.push_back(left[best]);
            left.erase(left.begin() + static_cast<std::ptrdiff_t>(best));
        }
        chain.insert(chain.end(), left.begin(), left.end());
        for (size_t i = 1; i < chain.size(); ++i)
            dag.add(chain[i - 1], chain[i], edge_reason(passes, chain[i - 1], chain[i], name));
        u.modifiers = std::move(chain);
    }

    // `needs[p]`: the passes whose versions p reads, which must therefore run when p runs.
    std::vector<std::vector<size_t>> needs(passes.size());
    for (const auto &[name, u] : usage) {
        const auto chain = u.writers();
        if (chain.empty()) continue; // read but never written: an error only if a reader lives
        for (size_t i = 1; i < chain.size(); ++i) {
            dag.add(chain[i - 1], chain[i], edge_reason(passes, chain[i - 1], chain[i], name));
            needs[chain[i]].push_back(chain[i - 1]);
        }
        for (size_t r : u.readers) {
            needs[r].push_back(chain.back());
            if (!persistent.count(name)) dag.add(chain.back(), r, edge_reason(passes, chain.back(), r, name));
        }
    }
    // A persistent read sees this frame's version unless the reader feeds its writers; then it
    // sees last frame's and must run before the first writer overwrites it.
    for (size_t r = 0; r < passes.size(); ++r)
        for (const auto &name : reads[r]) {
            if (!persistent.count(name) || contains(writes[r], name)) continue;
            const auto chain = usage[name].writers();
            if (chain.empty()) continue;
            if (dag.reaches(r, chain.back()))
                dag.add(r, chain.front(),
                        "'" + passes[r].name + "' reads last frame's '" + name + "' before '" +
                            passes[chain.front()].name + "' overwrites it");
            else dag.add(chain.back(), r, edge_reason(passes, chain.back(), r, name));
        }
    const auto sorted = dag.sort(passes);

    std::vector<bool> live(passes.size());
    std::vector<size_t> work;
    for (size_t i = 0; i < passes.size(); ++i)
        if (passes[i].side_effect) work.push_back(i);
    for (const auto &o : outputs) work.push_back(usage[o].writers().back());
    while (!work.empty()) {
        size_t p = work.back();
        work.pop_back();
        if (live[p]) continue;
        live[p] = true;
        work.insert(work.end(), needs[p].begin(), needs[p].end());
    }

    // Producers are checked for live passes only, as Filament does: a culled pass never runs,
    // so its unmet reads cannot matter (a debug view that outputs terrain.normals needs no sky
    // for terrain.draw, which nothing reads).
    auto first_live = [&](const std::vector<size_t> &users) {
        auto it = std::find_if(users.begin(), users.end(), [&](size_t p) { return live[p]; });
        return it == users.end() ? std::optional<size_t>{} : std::optional<size_t>{*it};
    };
    for (const auto &[name, u] : usage) {
        if (!u.creators.empty()) continue;
        const bool keeps = persistent.count(name) > 0;
        // A persistent resource holds last frame's contents, so it may be modified with no creator.
        if (auto m = first_live(u.modifiers); m && !keeps)
            throw GraphError(describe(passes[*m]) + " modifies resource '" + name +
                             "' (reads and writes it) but no pass creates it; add a pass that "
                             "writes '" +
                             name + "' without reading it, or declare it persistent");
        if (auto r = first_live(u.readers); r && u.modifiers.empty())
            throw GraphError(describe(passes[*r]) + " reads " + (keeps ? "persistent " : "") + "resource '" + name +
                             "' but no pass writes it (missing producer); add a pass that writes '" + name +
                             "' or remove the read");
    }

    CompiledGraph g;
    for (size_t i = 0; i < passes.size(); ++i)
        if (!live[i]) g.culled.push_back(i);
    std::unordered_map<std::string, size_t> last; // resource -> position in g.order
    for (size_t p : sorted) {
        if (!live[p]) continue;
        CompiledPass cp{p, {}, {}};
        auto touches = reads[p];
        for (const auto &w : writes[p])
            if (!contains(touches, w)) touches.push_back(w);
        for (const auto &name : touches) {
            if (!last.count(name)) {
                g.live_resources.push_back(name);
                if (!persistent.count(name)) cp.first_use.push_back(name);
            }
            last[name] = g.order.size();
        }
        g.order.push_back(std::move(cp));
    }
    // Outputs stay alive past the last pass; persistent resources are never returned.
    for (const auto &name : g.live_resources)
        if (!persistent.count(name) && !contains(outputs, name)) g.order[last[name]].last_use.push_back(name);
    return g;
}

} // namespace

TextureKey texture_key(const ResourceInfo &r, uint32_t width, uint32_t height) {
    uint32_t w = r.width, h = r.height;
    if (w == 0) {
        w = std::max(1u, static_cast<uint32_t>(std::lround(width * r.scale)));
        h = std::max(1u, static_cast<uint32_t>(std::lround(height * r.scale)));
    }
    return {r.format, w, h, r.layers, r.cube};
}

uint64_t bytes_per_texel(atoll_format format) {
    switch (format) {
    case ATOLL_FORMAT_RGBA16F: return 8;
    case ATOLL_FORMAT_RGBA8: return 4;
    case ATOLL_FORMAT_RGBA32F: return 16;
    case ATOLL_FORMAT_R32F: return 4;
    case ATOLL_FORMAT_DEPTH32F: return 4;
    case ATOLL_FORMAT_DEPTH24_STENCIL8: return 4;
    default:
        throw std::invalid_argument("bytes_per_texel: unknown atoll_format " +
                                    std::to_string(static_cast<int64_t>(format)) +
                                    "; add it to bytes_per_texel in core/graph/frame_graph.cpp");
    }
}

TexturePool::~TexturePool() {
    for (const auto &e : entries_) allocator_.destroy(e.texture);
}

uint32_t TexturePool::acquire(const TextureKey &key) {
    for (auto &e : entries_)
        if (!e.in_use && e.key == key) {
            e.in_use = true;
            return e.texture;
        }
    entries_.push_back({key, allocator_.create(key), true});
    return entries_.back().texture;
}

void TexturePool::release(uint32_t texture) {
    auto it = std::find_if(entries_.begin(), entries_.end(),
                           [&](const Entry &e) { return e.texture == texture && e.in_use; });
    if (it == entries_.end())
        throw std::logic_error("TexturePool::release: texture " + std::to_string(texture) +
                               " is not in use from this pool (released twice or never acquired); "
                               "release only what acquire returned, once");
    it->in_use = false;
}

void TexturePool::clear() {
    std::erase_if(entries_, [&](const Entry &e) {
        if (!e.in_use) allocator_.destroy(e.texture);
        return !e.in_use;
    });
}

uint64_t TexturePool::allocated_bytes() const {
    uint64_t total = 0;
    for (const auto &e : entries_) {
        // A cube's six faces and its mip chain (a third more).
        const uint64_t layers = e.key.cube ? 8 : std::max(1u, e.key.layers);
        total += uint64_t(e.key.width) * e.key.height * layers * bytes_per_texel(e.key.format);
    }
    return total;
}

} // namespace atl::graph
