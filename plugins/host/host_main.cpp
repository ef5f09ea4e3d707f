// plugin_host: loads the sample deformer module and runs one scenario against it.
//
//   plugin_host MODULE retarget DATA_DIR TARGET OUT.obj [D_C,D_B,D_R [repair]]
//                                                       template -> TARGET, muscle pack deformed,
//                                                       written to OUT.obj
//   plugin_host MODULE concurrent DATA_DIR              four nodes on four threads == sequential
//   plugin_host MODULE dirty DATA_DIR                   what each input change recomputes
//   plugin_host MODULE reload DATA_DIR COUNT            load, use, unload COUNT times
//   plugin_host MODULE cancel DATA_DIR                  an interrupt during the bind
//   plugin_host MODULE statuses DATA_DIR                cagecast failures as host statuses
//
// DATA_DIR holds the sample characters (NAME.obj, NAME.skeleton.json) and template_muscles.obj.
// Exit status 0 when every check passed.
#include "plugin_host.hpp"
#include "sample_io.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace {

using plugin_host::Computation;
using plugin_host::HostError;
using plugin_host::Node;
using plugin_host::PluginHost;
using plugin_host::status_name;

int failures = 0;

void expect(bool condition, const std::string& what) {
    std::printf("%s %s\n", condition ? "ok  " : "FAIL", what.c_str());
    std::fflush(stdout);
    failures += condition ? 0 : 1;
}

void expect_status(host_status got, host_status want, const std::string& what, const Node& node) {
    expect(got == want, what + ": " + status_name(got) + (got == want ? "" : std::string(", expected ") + status_name(want)) +
                            (got == HOST_SUCCESS ? "" : std::string(" (") + node.last_error() + ")"));
}

// Sample data read with the shared C readers, freed with the object.
struct Polygons {
    sample_polygons data{};
    explicit Polygons(const std::string& path) {
        char error[512];
        if (sample_read_obj(path.c_str(), &data, error, sizeof error) != 0) {
            throw HostError(error);
        }
    }
    Polygons(const Polygons&) = delete;
    Polygons& operator=(const Polygons&) = delete;
    ~Polygons() { sample_polygons_free(&data); }
    std::vector<double> points() const { return std::vector<double>(data.positions, data.positions + 3 * data.vertex_count); }
};

struct Rig {
    sample_skeleton data{};
    explicit Rig(const std::string& path) {
        char error[512];
        if (sample_read_skeleton(path.c_str(), &data, error, sizeof error) != 0) {
            throw HostError(error);
        }
    }
    Rig(const Rig&) = delete;
    Rig& operator=(const Rig&) = delete;
    ~Rig() { sample_skeleton_free(&data); }
};

struct Character {
    Polygons skin;
    Rig rig;
    Character(const std::string& data, const std::string& name) : skin(data + "/" + name + ".obj"), rig(data + "/" + name + ".skeleton.json") {}
};

const char* const targets[] = {"muscular", "fat", "chubby", "slim_female"};

void connect(Node& node, const Character& template_character, const Character& target) {
    const host_status statuses[] = {
        node.set_mesh("templateSkin", template_character.skin.data), node.set_skeleton("templateSkeleton", template_character.rig.data),
        node.set_mesh("targetSkin", target.skin.data), node.set_skeleton("targetSkeleton", target.rig.data),
        node.set_string("endJoints", "hand_l,hand_r,foot_l,foot_r,head")};
    for (const host_status status : statuses) {
        if (status != HOST_SUCCESS) {
            throw HostError(std::string("setAttr failed: ") + status_name(status) + " " + node.last_error());
        }
    }
}

// Every `step`-th point of the muscle pack: enough to exercise the nodes, small enough to bind fast.
std::vector<double> every_nth_point(const Polygons& mesh, std::size_t step) {
    std::vector<double> points;
    for (std::size_t v = 0; v < mesh.data.vertex_count; v += step) {
        points.insert(points.end(), mesh.data.positions + 3 * v, mesh.data.positions + 3 * v + 3);
    }
    return points;
}

void deform_or_throw(Node& node, std::vector<double>& points, const Computation* computation = nullptr) {
    const host_status status = node.deform(points, computation);
    if (status != HOST_SUCCESS) {
        throw HostError(std::string("deform failed: ") + status_name(status) + " " + node.last_error());
    }
}

// ---------------------------------------------------------------- scenarios

void retarget(PluginHost& host, const std::string& data, const std::string& target_name, const std::string& output, const std::string& density,
              bool repair) {
    const Character template_character(data, "template");
    const Character target(data, target_name);
    const Polygons muscles(data + "/template_muscles.obj");
    Node node = host.create_node("cageRetarget");
    connect(node, template_character, target);
    int d[3] = {8, 8, 4};
    if (!density.empty() && std::sscanf(density.c_str(), "%d,%d,%d", &d[0], &d[1], &d[2]) != 3) {
        throw HostError("density must read D_C,D_B,D_R, not " + density);
    }
    if (node.set_int3("density", d[0], d[1], d[2]) != HOST_SUCCESS || node.set_bool("repair", repair) != HOST_SUCCESS) {
        throw HostError(std::string("setAttr failed: ") + node.last_error());
    }
    std::vector<double> points = muscles.points();
    deform_or_throw(node, points);
    if (repair) {
        expect(node.output("templateIntersectionsLeft") == 0 && node.output("targetIntersectionsLeft") == 0,
               "the repaired cages have no self-intersections left");
    }
    expect(sample_write_polygons_obj(output.c_str(), &muscles.data, points.data()) == 0, "muscle pack deformed into " + target_name + " -> " + output);
}

void concurrent(PluginHost& host, const std::string& data) {
    const Character template_character(data, "template");
    std::vector<std::unique_ptr<Character>> characters;
    for (const char* name : targets) {
        characters.push_back(std::make_unique<Character>(data, name));
    }
    const Polygons muscles(data + "/template_muscles.obj");
    const std::vector<double> rest = every_nth_point(muscles, 8);
    const auto evaluate = [&](std::size_t i, std::vector<double>& out) {
        Node node = host.create_node("cageRetarget");
        node.set_bool("repair", false);  // on by default; these checks are about other inputs
    node.set_bool("repair", false);  // on by default; these checks are about other inputs
        connect(node, template_character, *characters[i]);
        out = rest;
        deform_or_throw(node, out);
    };
    std::vector<std::vector<double>> sequential(4), parallel(4);
    for (std::size_t i = 0; i < 4; ++i) {
        evaluate(i, sequential[i]);
    }
    std::vector<std::string> errors(4);
    std::vector<std::thread> threads;
    for (std::size_t i = 0; i < 4; ++i) {
        threads.emplace_back([&, i] {
            try {
                evaluate(i, parallel[i]);
            } catch (const std::exception& error) {
                errors[i] = error.what();
            }
        });
    }
    for (std::thread& thread : threads) {
        thread.join();
    }
    for (std::size_t i = 0; i < 4; ++i) {
        expect(errors[i].empty() && parallel[i] == sequential[i] && parallel[i] != rest,
               std::string(targets[i]) + ": " + std::to_string(rest.size() / 3) + " points on its own thread equal the sequential result bit for bit" +
                   (errors[i].empty() ? "" : " (" + errors[i] + ")"));
    }
}

struct Counts {
    int64_t template_cages, target_cages, bindings, deformations;
    bool operator==(const Counts& o) const {
        return template_cages == o.template_cages && target_cages == o.target_cages && bindings == o.bindings && deformations == o.deformations;
    }
};

Counts counts_of(Node& node) {
    return Counts{node.output("templateCageBuilds"), node.output("targetCageBuilds"), node.output("bindingComputations"), node.output("deformations")};
}

std::string describe(const Counts& c) {
    return "template cages " + std::to_string(c.template_cages) + ", target cages " + std::to_string(c.target_cages) + ", bindings " +
           std::to_string(c.bindings) + ", deformations " + std::to_string(c.deformations);
}

void expect_counts(Node& node, const Counts& want, const std::string& what) {
    const Counts got = counts_of(node);
    expect(got == want, what + ": " + describe(got) + (got == want ? "" : " (expected " + describe(want) + ")"));
}

void dirty(PluginHost& host, const std::string& data) {
    const Character template_character(data, "template");
    const Character muscular(data, "muscular");
    const Character fat(data, "fat");
    const Polygons muscles(data + "/template_muscles.obj");
    const std::vector<double> rest = every_nth_point(muscles, 8);
    Node node = host.create_node("cageRetarget");
    node.set_bool("repair", false);  // on by default; these checks are about other inputs
    connect(node, template_character, muscular);

    std::vector<double> points = rest;
    deform_or_throw(node, points);
    expect_counts(node, {1, 1, 1, 1}, "first evaluation builds both cages and the binding");
    const std::vector<double> into_muscular = points;

    points = rest;
    deform_or_throw(node, points);
    expect_counts(node, {1, 1, 1, 2}, "evaluating again with nothing dirty only deforms");
    expect(points == into_muscular, "  and gives the same points");

    node.set_mesh("targetSkin", fat.skin.data);
    node.set_skeleton("targetSkeleton", fat.rig.data);
    points = rest;
    deform_or_throw(node, points);
    expect_counts(node, {1, 2, 1, 3}, "a new target rebuilds the target cage and re-deforms, keeping the binding");
    std::vector<double> into_fat = points;

    node.set_mesh("targetSkin", fat.skin.data);
    points = rest;
    deform_or_throw(node, points);
    expect_counts(node, {1, 3, 1, 4}, "setting only the target skin again rebuilds only the target cage");
    expect(points == into_fat, "  and gives the same points");

    Node fresh = host.create_node("cageRetarget");
    fresh.set_bool("repair", false);
    connect(fresh, template_character, fat);
    std::vector<double> fresh_points = rest;
    deform_or_throw(fresh, fresh_points);
    expect(fresh_points == into_fat, "the reused binding gives what a fresh node computes");

    node.set_mesh("templateSkin", template_character.skin.data);
    points = rest;
    deform_or_throw(node, points);
    expect_counts(node, {2, 3, 2, 5}, "a new template rebuilds the template cage and the binding");

    node.set_int3("density", 8, 4, 2);
    points = rest;
    deform_or_throw(node, points);
    expect_counts(node, {3, 4, 3, 6}, "new densities rebuild both cages and the binding");
    expect(node.output("cageVertexCount") == 508, "  (the 8,4,2 cage has 508 vertices)");

    std::vector<double> other_geometry = every_nth_point(muscles, 9);
    deform_or_throw(node, other_geometry);
    expect_counts(node, {3, 4, 4, 7}, "other input geometry rebinds, without rebuilding cages");

    node.set_bool("repair", true);
    deform_or_throw(node, other_geometry);
    expect_counts(node, {4, 5, 5, 8}, "turning the repair on rebuilds (and repairs) both cages and the binding");
    expect(node.output("templateIntersectionsLeft") == 0 && node.output("targetIntersectionsLeft") == 0,
           "  the repaired cages have no self-intersections left");

    node.set_mesh("targetSkin", fat.skin.data);
    deform_or_throw(node, other_geometry);
    expect_counts(node, {5, 6, 6, 9}, "with the repair on, a new target skin re-repairs the pair, so the binding is recomputed");
}

void reload(const std::string& module, const std::string& data, int count) {
    const Character template_character(data, "template");
    const Polygons muscles(data + "/template_muscles.obj");
    const std::vector<double> rest = every_nth_point(muscles, 64);
    std::vector<double> first;
    int matching = 0;
    for (int round = 0; round < count; ++round) {
        PluginHost host(module);
        Node node = host.create_node("cageRetarget");
        node.set_bool("repair", false);  // on by default; these checks are about other inputs
    node.set_bool("repair", false);  // on by default; these checks are about other inputs
        connect(node, template_character, template_character);
        node.set_int3("density", 4, 1, 1);
        std::vector<double> points = rest;
        deform_or_throw(node, points);
        if (round == 0) {
            first = points;
        }
        matching += points == first ? 1 : 0;
    }
    expect(matching == count, "loaded, used and unloaded the module " + std::to_string(count) + " times with the same result");
}

void cancel(PluginHost& host, const std::string& data) {
    const Character template_character(data, "template");
    const Character muscular(data, "muscular");
    const Polygons muscles(data + "/template_muscles.obj");
    const std::vector<double> rest = every_nth_point(muscles, 8);
    Node node = host.create_node("cageRetarget");
    node.set_bool("repair", false);  // on by default; these checks are about other inputs
    connect(node, template_character, muscular);

    Computation interrupted;
    interrupted.interrupt_during("bind");
    std::vector<double> points = rest;
    expect_status(node.deform(points, &interrupted), HOST_INTERRUPTED, "an interrupt during the bind", node);
    expect(interrupted.saw_stage("cage") && interrupted.saw_stage("bind"), "  progress went through the cages to the bind");
    expect(points == rest, "  the points are left as they were");
    expect_counts(node, {1, 1, 0, 0}, "  the cages are kept, no binding is stored");

    Computation plain;
    deform_or_throw(node, points, &plain);
    expect_counts(node, {1, 1, 1, 1}, "the next evaluation binds and deforms without rebuilding the cages");
    expect(points != rest, "  and moves the points");
}

void statuses(PluginHost& host, const std::string& data) {
    const Character template_character(data, "template");
    const Character muscular(data, "muscular");
    const Polygons muscles(data + "/template_muscles.obj");
    std::vector<double> points = every_nth_point(muscles, 64);

    Node node = host.create_node("cageRetarget");
    node.set_bool("repair", false);  // on by default; these checks are about other inputs
    expect_status(node.deform(points), HOST_INVALID_PARAMETER, "deform with no inputs (CAGECAST_NULL_ARGUMENT)", node);
    expect_status(node.set_bool("templateSkin", true), HOST_INVALID_PARAMETER, "a bool for a mesh attribute", node);
    expect_status(node.set_bool("wobble", true), HOST_UNKNOWN_PARAMETER, "an attribute the node does not have", node);
    connect(node, template_character, muscular);

    node.set_string("endJoints", "hand_l,hand_r,foot_l,foot_r,tail");
    expect_status(node.deform(points), HOST_NOT_FOUND, "an end joint the rig lacks (CAGECAST_JOINT_NOT_FOUND)", node);
    node.set_string("endJoints", "hand_l,hand_r,foot_l,foot_r,head");

    node.set_int3("density", 7, 4, 2);
    expect_status(node.deform(points), HOST_INVALID_PARAMETER, "an odd cross-section density (CAGECAST_INVALID_ARGUMENT)", node);
    node.set_int3("density", 8, 4, 2);

    sample_polygons open_skin = template_character.skin.data;
    open_skin.face_count -= 1;
    open_skin.index_count -= open_skin.face_counts[open_skin.face_count];
    node.set_mesh("targetSkin", open_skin);
    expect_status(node.deform(points), HOST_INVALID_PARAMETER, "a target skin with a hole (CAGECAST_OPEN_SURFACE)", node);
    expect(std::strstr(node.last_error(), "CAGECAST_OPEN_SURFACE") != nullptr, "  the message names the cagecast status");
    node.set_mesh("targetSkin", muscular.skin.data);

    std::vector<double> bad = points;
    bad[4] = std::numeric_limits<double>::quiet_NaN();
    expect_status(node.deform(bad), HOST_INVALID_PARAMETER, "a NaN in the input geometry (CAGECAST_NON_FINITE_POINT)", node);

    expect_status(node.deform(points), HOST_SUCCESS, "all inputs fixed", node);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 4) {
        std::fprintf(stderr, "usage: %s MODULE retarget|concurrent|dirty|reload|cancel|statuses DATA_DIR [...]\n", argv[0]);
        return 2;
    }
    const std::string module = argv[1], command = argv[2], data = argv[3];
    try {
        if (command == "reload" && argc == 5) {
            reload(module, data, std::atoi(argv[4]));
        } else {
            PluginHost host(module);
            expect(host.has_type("cageRetarget") && !host.messages().empty(), "initializePlugin registered cageRetarget: " +
                                                                                  (host.messages().empty() ? std::string() : host.messages()[0]));
            if (command == "retarget" && argc >= 6 && argc <= 8) {
                retarget(host, data, argv[4], argv[5], argc >= 7 ? argv[6] : "", argc == 8 && std::strcmp(argv[7], "repair") == 0);
            } else if (command == "concurrent") {
                concurrent(host, data);
            } else if (command == "dirty") {
                dirty(host, data);
            } else if (command == "cancel") {
                cancel(host, data);
            } else if (command == "statuses") {
                statuses(host, data);
            } else {
                std::fprintf(stderr, "unknown command or arguments: %s\n", command.c_str());
                return 2;
            }
        }
    } catch (const std::exception& error) {
        std::fprintf(stderr, "FAIL %s\n", error.what());
        return 1;
    }
    if (failures != 0) {
        std::fprintf(stderr, "%d check(s) failed\n", failures);
        return 1;
    }
    std::printf("all checks passed\n");
    return 0;
}
