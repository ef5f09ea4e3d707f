// cagecast.hpp: owners free their handles, errors carry status and message, exceptions thrown
// by a progress callback cancel the call and reach the caller, and nothing leaks on the way
// (run under ASan/LSan in the sanitizer build).
//
//   raii_test SKIN.obj SKELETON.json
#include "cagecast.hpp"
#include "checks.hpp"
#include "sample_io.h"

#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace {

// Failures go to stderr, apart from the "ok" lines.
void expect(bool condition, const std::string& what) { checks::expect(condition, what, stderr); }

// Runs `body` and returns the status of the cagecast::Error it throws (CAGECAST_OK if none).
template <class Body>
cagecast_status status_thrown_by(Body&& body, std::string* message = nullptr) {
    try {
        body();
    } catch (const cagecast::Error& error) {
        if (message != nullptr) {
            *message = error.what();
        }
        return error.status();
    }
    return CAGECAST_OK;
}

static_assert(!std::is_copy_constructible_v<cagecast::Mesh> && !std::is_copy_assignable_v<cagecast::Cage>, "owners are move-only");
static_assert(std::is_nothrow_move_constructible_v<cagecast::Skeleton> && std::is_nothrow_move_assignable_v<cagecast::Cage>,
              "moves never throw");

const double tetra_positions[12] = {1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1};
const uint32_t tetra_counts[4] = {3, 3, 3, 3};
const uint32_t tetra_indices[12] = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2};

void check_errors_and_moves() {
    std::string message;
    const cagecast_status open = status_thrown_by(
        [] { cagecast::Mesh::create(tetra_positions, cagecast::Span<uint32_t>(tetra_counts, 3), cagecast::Span<uint32_t>(tetra_indices, 9)); },
        &message);
    expect(open == CAGECAST_OPEN_SURFACE, "open mesh throws CAGECAST_OPEN_SURFACE");
    expect(message.find("CAGECAST_OPEN_SURFACE: ") == 0 && message.find("boundary") != std::string::npos,
           "the message holds the status name and the library's explanation");
    expect(status_thrown_by([] { cagecast::Mesh::create(cagecast::Span<double>(tetra_positions, 11), tetra_counts, tetra_indices); }) ==
               CAGECAST_INVALID_ARGUMENT,
           "positions that are not triples are refused");

    cagecast::Mesh first = cagecast::Mesh::create(tetra_positions, tetra_counts, tetra_indices);
    cagecast::Mesh second = std::move(first);
    expect(!first && second && second.triangle_count() == 4 && second.genus() == 0, "a moved mesh keeps its handle");
    first = std::move(second);
    expect(first && !second && first.triangles().size() == 12, "move assignment transfers the handle");
    first = cagecast::Mesh();
    expect(!first, "assigning an empty owner frees the handle");

    const double joints[9] = {0, 0, 0, 0, 1, 0, 0, 2, 0};
    const int32_t parents[3] = {-1, 0, 1};
    const cagecast::Skeleton chain = cagecast::Skeleton::create(joints, parents, {"root", "middle", "tip"});
    expect(chain.find_joint("tip") == 2, "find_joint");
    expect(status_thrown_by([&] { chain.find_joints({"root", "wrist"}); }, &message) == CAGECAST_JOINT_NOT_FOUND &&
               message.find("wrist") != std::string::npos,
           "an unknown joint throws CAGECAST_JOINT_NOT_FOUND naming it");
    expect(status_thrown_by([&] { cagecast::Skeleton::create(joints, parents, {"root"}); }) == CAGECAST_MALFORMED_SKELETON,
           "a wrong number of names is refused");
}

struct Character {
    cagecast::Mesh skin;
    cagecast::Skeleton skeleton;
};

Character read_character(const char* skin_path, const char* skeleton_path) {
    char error[512];
    sample_polygons polygons{};
    sample_skeleton rig{};
    if (sample_read_obj(skin_path, &polygons, error, sizeof error) != 0 || sample_read_skeleton(skeleton_path, &rig, error, sizeof error) != 0) {
        sample_polygons_free(&polygons);
        throw std::runtime_error(error);
    }
    std::vector<std::string> names(rig.names, rig.names + rig.joint_count);
    Character character;
    try {
        character.skin = cagecast::Mesh::create(cagecast::Span<double>(polygons.positions, 3 * polygons.vertex_count),
                                                cagecast::Span<uint32_t>(polygons.face_counts, polygons.face_count),
                                                cagecast::Span<uint32_t>(polygons.face_indices, polygons.index_count));
        character.skeleton = cagecast::Skeleton::create(cagecast::Span<double>(rig.positions, 3 * rig.joint_count),
                                                        cagecast::Span<int32_t>(rig.parents, rig.joint_count), names);
    } catch (...) {
        sample_polygons_free(&polygons);
        sample_skeleton_free(&rig);
        throw;
    }
    sample_polygons_free(&polygons);
    sample_skeleton_free(&rig);
    return character;
}

void check_cage(const Character& character) {
    const std::vector<uint32_t> ends = character.skeleton.find_joints({"hand_l", "hand_r", "foot_l", "foot_r", "head"});
    const cagecast::Cage cage = cagecast::Cage::build(character.skin, character.skeleton, ends, cagecast::cage_options(8, 4, 2));
    expect(cage.vertex_count() == cage.stats().vertex_count && 2 * cage.vertex_count() == cage.triangle_count() + 4,
           "the cage is a closed triangle mesh");
    expect(cage.positions().size() == 3 * cage.vertex_count() && cage.sources().barycentrics.size() == 3 * cage.vertex_count(),
           "positions and sources come out whole");

    expect(status_thrown_by([&] {
               cagecast::Cage::build(character.skin, character.skeleton, ends, cagecast::cage_options(8, 4, 2),
                                     [](const char*, double) { return false; });
           }) == CAGECAST_CANCELLED,
           "a progress callback returning false cancels with CAGECAST_CANCELLED");

    // Points halfway between the cage's vertices and their centroid.
    std::vector<double> points = cage.positions();
    double centroid[3] = {0, 0, 0};
    for (std::size_t i = 0; i < points.size(); ++i) {
        centroid[i % 3] += points[i] / static_cast<double>(cage.vertex_count());
    }
    for (std::size_t i = 0; i < points.size(); ++i) {
        points[i] = 0.5 * (points[i] + centroid[i % 3]);
    }
    cagecast::Binding binding = cagecast::Binding::create(cage, points);
    const cagecast::Binding moved = std::move(binding);
    expect(!binding && moved.point_count() == cage.vertex_count(), "a binding moves like the other owners");
    const std::vector<double> deformed = moved.deform(cage);
    expect(cagecast::map_points(cage, cage, points) == deformed && moved.deform_positions(cage.positions()) == deformed,
           "map_points and deform_positions equal deform bit for bit");
    const cagecast::Binding hosted = cagecast::Binding::create_for_cage(cage.positions(), cage.triangles(), points);
    const std::vector<uint32_t> rows = {0, 5};
    expect(hosted.deform(cage) == deformed && hosted.weights(rows) == moved.weights(rows) &&
               hosted.weights(rows).size() == 2 * cage.vertex_count(),
           "a binding to the host's copy of the cage equals the built cage's");
    std::vector<uint32_t> open_triangles = cage.triangles();
    open_triangles.resize(open_triangles.size() - 3);
    expect(status_thrown_by([&] { cagecast::Binding::create_for_cage(cage.positions(), open_triangles, points); }) == CAGECAST_HOST_CAGE_OPEN,
           "an open host cage throws CAGECAST_HOST_CAGE_OPEN");
    std::vector<double> short_buffer(deformed.size() - 1);
    expect(status_thrown_by([&] { moved.deform(cage, short_buffer); }) == CAGECAST_BUFFER_TOO_SMALL,
           "deform into a short buffer throws CAGECAST_BUFFER_TOO_SMALL");
    expect(status_thrown_by([&] { cagecast::Binding::create(cage, cagecast::Span<double>()); }) == CAGECAST_EMPTY_POINTS,
           "binding no points throws CAGECAST_EMPTY_POINTS");
    const cagecast_distance_stats distance = cagecast::measure_distance(points, character.skin);
    expect(distance.count == cage.vertex_count() && distance.mean > 0 && distance.max >= distance.mean, "measure_distance");

    cagecast::Cage repaired = cagecast::Cage::build(character.skin, character.skeleton, ends, cagecast::cage_options(8, 4, 2));
    expect(status_thrown_by([&] { repaired.repair(character.skin, cagecast::repair_options(), [](const char*, double) { return false; }); }) ==
                   CAGECAST_CANCELLED &&
               repaired.positions() == cage.positions(),
           "a cancelled repair throws CAGECAST_CANCELLED and leaves the cage as it was");
    const cagecast_repair_report report = repaired.repair(character.skin);
    expect(report.intersecting_pairs_before > 0 && report.intersecting_pairs_after == 0 && repaired.triangles() == cage.triangles() &&
               repaired.positions() != cage.positions(),
           "repair removes the self-intersections (" + std::to_string(report.intersecting_pairs_before) + " pairs), keeping the triangles");

    cagecast::Cage first = cagecast::Cage::build(character.skin, character.skeleton, ends, cagecast::cage_options(8, 4, 2));
    cagecast::Cage second = cagecast::Cage::build(character.skin, character.skeleton, ends, cagecast::cage_options(8, 4, 2));
    const cagecast::PairRepairReport pair = cagecast::repair_pair(first, character.skin, second, character.skin);
    expect(pair.template_report.intersecting_pairs_after == 0 && first.positions() == second.positions() && first.positions() != cage.positions(),
           "repair_pair of a cage with its twin repairs both alike");
    cagecast::Cage coarse = cagecast::Cage::build(character.skin, character.skeleton, ends, cagecast::cage_options(4, 1, 1));
    expect(status_thrown_by([&] { cagecast::repair_pair(first, character.skin, coarse, character.skin); }) == CAGECAST_CONNECTIVITY_MISMATCH,
           "repair_pair of cages with different triangles throws CAGECAST_CONNECTIVITY_MISMATCH");

    for (int round = 0; round < 20; ++round) {
        bool caught = false;
        try {
            cagecast::Cage::build(character.skin, character.skeleton, ends, cagecast::cage_options(8, 4, 2),
                                  [](const char* stage, double) -> bool { throw std::runtime_error(std::string("interrupted in ") + stage); });
        } catch (const std::runtime_error& error) {
            caught = std::strcmp(error.what(), "interrupted in cage") == 0;
        }
        if (!caught) {
            expect(false, "the progress callback's own exception reaches the caller");
            return;
        }
    }
    expect(true, "the progress callback's own exception reaches the caller (20 rounds)");
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: %s SKIN.obj SKELETON.json\n", argv[0]);
        return 2;
    }
    try {
        check_errors_and_moves();
        check_cage(read_character(argv[1], argv[2]));
    } catch (const std::exception& error) {
        std::fprintf(stderr, "FAIL unexpected exception: %s\n", error.what());
        return 1;
    }
    return checks::summary();
}
