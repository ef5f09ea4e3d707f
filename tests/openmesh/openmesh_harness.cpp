// OpenMesh harness: cagecast's C API fed and checked by an independent mesh library.
//
//   openmesh_harness characters DATA_DIR   read each sample character with OpenMesh, build (and
//                                          repair) its cage through the C API, check the cage with
//                                          OpenMesh's own topology queries
//   openmesh_harness muscles DATA_DIR      read the muscle pack with OpenMesh and check it is a set
//                                          of closed oriented surfaces; the C API must accept each
//   openmesh_harness broken WORK_DIR       write open, non-manifold and NaN meshes as OBJ, OFF and
//                                          PLY, read them with OpenMesh, expect the C API's statuses
//   openmesh_harness distances DATA_DIR    map the template skin into each character through the C
//                                          API; a brute-force point-to-triangle distance over a
//                                          sample of mapped points must agree with the library's
//                                          cagecast_mesh_measure_distance mean (2% relative)
//
// Note on precision: OpenMesh's OBJ reader parses coordinates as float, so positions read here
// differ from cagecast's own reader in the 8th digit; the checks are topological or use the
// positions as OpenMesh delivers them.
#include "cagecast.hpp"
#include "checks.hpp"
#include "sample_io.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

struct DoubleTraits : public OpenMesh::DefaultTraits {
    using Point = OpenMesh::Vec3d;
    using Normal = OpenMesh::Vec3d;
};
using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<DoubleTraits>;
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

using checks::expect;

PolyMesh read_with_openmesh(const std::string& path) {
    PolyMesh mesh;
    OpenMesh::IO::Options options;
    if (!OpenMesh::IO::read_mesh(mesh, path, options)) {
        throw std::runtime_error("OpenMesh cannot read " + path);
    }
    return mesh;
}

// The polygons of an OpenMesh mesh in the layout of cagecast_mesh_create.
struct Polygons {
    std::vector<double> positions;
    std::vector<uint32_t> face_counts;
    std::vector<uint32_t> face_indices;
};

Polygons polygons_of(const PolyMesh& mesh) {
    Polygons out;
    out.positions.reserve(3 * mesh.n_vertices());
    for (const auto vertex : mesh.vertices()) {
        const auto& p = mesh.point(vertex);
        out.positions.insert(out.positions.end(), {p[0], p[1], p[2]});
    }
    for (const auto face : mesh.faces()) {
        uint32_t corners = 0;
        for (const auto vertex : mesh.fv_range(face)) {
            out.face_indices.push_back(static_cast<uint32_t>(vertex.idx()));
            ++corners;
        }
        out.face_counts.push_back(corners);
    }
    return out;
}

cagecast::Mesh to_cagecast(const PolyMesh& mesh) {
    const Polygons polygons = polygons_of(mesh);
    return cagecast::Mesh::create(polygons.positions, polygons.face_counts, polygons.face_indices);
}

// Topology as OpenMesh sees it.
struct Topology {
    std::size_t faces_refused = 0;  // faces OpenMesh's add_face could not insert
    std::size_t boundary_halfedges = 0;
    std::size_t non_manifold_vertices = 0;
    long euler_characteristic = 0;
};

template <class Mesh>
Topology topology_of(const Mesh& mesh) {
    Topology topology;
    for (const auto halfedge : mesh.halfedges()) {
        topology.boundary_halfedges += mesh.is_boundary(halfedge) ? 1 : 0;
    }
    for (const auto vertex : mesh.vertices()) {
        topology.non_manifold_vertices += mesh.is_manifold(vertex) ? 0 : 1;
    }
    topology.euler_characteristic = static_cast<long>(mesh.n_vertices()) - static_cast<long>(mesh.n_edges()) + static_cast<long>(mesh.n_faces());
    return topology;
}

bool closed_sphere(const Topology& topology) {
    return topology.faces_refused == 0 && topology.boundary_halfedges == 0 && topology.non_manifold_vertices == 0 &&
           topology.euler_characteristic == 2;
}

std::string describe(const Topology& topology) {
    return "refused faces " + std::to_string(topology.faces_refused) + ", boundary halfedges " +
           std::to_string(topology.boundary_halfedges) + ", non-manifold vertices " + std::to_string(topology.non_manifold_vertices) +
           ", Euler characteristic " + std::to_string(topology.euler_characteristic);
}

// The cage as an OpenMesh triangle mesh, counting the faces OpenMesh refuses.
TriMesh to_openmesh(const cagecast::Cage& cage, Topology* topology) {
    const std::vector<double> positions = cage.positions();
    const std::vector<uint32_t> triangles = cage.triangles();
    TriMesh mesh;
    std::vector<TriMesh::VertexHandle> vertices;
    for (std::size_t i = 0; i < positions.size(); i += 3) {
        vertices.push_back(mesh.add_vertex(TriMesh::Point(positions[i], positions[i + 1], positions[i + 2])));
    }
    std::size_t refused = 0;
    for (std::size_t t = 0; t < triangles.size(); t += 3) {
        const auto face = mesh.add_face(vertices[triangles[t]], vertices[triangles[t + 1]], vertices[triangles[t + 2]]);
        refused += face.is_valid() ? 0 : 1;
    }
    *topology = topology_of(mesh);
    topology->faces_refused = refused;
    return mesh;
}

// Six times the enclosed volume (positive when the faces point outward).
double signed_volume6(const TriMesh& mesh) {
    double sum = 0;
    for (const auto face : mesh.faces()) {
        OpenMesh::Vec3d corners[3];
        int k = 0;
        for (const auto vertex : mesh.fv_range(face)) {
            corners[k++] = mesh.point(vertex);
        }
        sum += OpenMesh::dot(corners[0], OpenMesh::cross(corners[1], corners[2]));
    }
    return sum;
}

cagecast::Skeleton read_skeleton(const std::string& path) {
    char error[512];
    sample_skeleton rig{};
    if (sample_read_skeleton(path.c_str(), &rig, error, sizeof error) != 0) {
        throw std::runtime_error(error);
    }
    const std::vector<std::string> names(rig.names, rig.names + rig.joint_count);
    try {
        cagecast::Skeleton skeleton = cagecast::Skeleton::create(cagecast::Span<double>(rig.positions, 3 * rig.joint_count),
                                                                 cagecast::Span<int32_t>(rig.parents, rig.joint_count), names);
        sample_skeleton_free(&rig);
        return skeleton;
    } catch (...) {
        sample_skeleton_free(&rig);
        throw;
    }
}

const char* const characters[] = {"template", "muscular", "fat", "chubby", "slim_female"};

// The (8, 4, 2) cage repaired through the C API: same triangles, no 3D self-intersections,
// and still closed and manifold for OpenMesh.
void check_repaired_cage(const char* name, const cagecast::Mesh& skin, const cagecast::Skeleton& skeleton, const std::vector<uint32_t>& ends) {
    cagecast::Cage cage = cagecast::Cage::build(skin, skeleton, ends, cagecast::cage_options(8, 4, 2));
    const std::vector<uint32_t> triangles = cage.triangles();
    const cagecast_repair_report report = cage.repair(skin);
    Topology topology;
    const TriMesh repaired = to_openmesh(cage, &topology);
    expect(report.intersecting_pairs_after == 0 && cage.triangles() == triangles && closed_sphere(topology) && signed_volume6(repaired) > 0,
           std::string(name) + ": repaired 8,4,2 cage (" + std::to_string(report.intersecting_pairs_before) + " -> " +
               std::to_string(report.intersecting_pairs_after) + " intersecting pairs, " + std::to_string(report.moved_vertices) +
               " vertices moved) keeps its triangles and stays closed and manifold (" + describe(topology) + ")");
}

void check_characters(const std::string& data) {
    std::vector<uint32_t> template_triangles;
    for (const char* name : characters) {
        const PolyMesh skin_mesh = read_with_openmesh(data + "/" + name + ".obj");
        const Topology skin_topology = topology_of(skin_mesh);
        expect(closed_sphere(skin_topology), std::string(name) + ": OpenMesh reads a closed genus-0 skin (" + describe(skin_topology) + ")");
        const cagecast::Mesh skin = to_cagecast(skin_mesh);
        expect(skin.genus() == 0 && skin.vertex_count() == skin_mesh.n_vertices(), std::string(name) + ": the C API agrees (genus 0)");

        const cagecast::Skeleton skeleton = read_skeleton(data + "/" + name + ".skeleton.json");
        const std::vector<uint32_t> ends = skeleton.find_joints({"hand_l", "hand_r", "foot_l", "foot_r", "head"});
        const cagecast::Cage cage = cagecast::Cage::build(skin, skeleton, ends);
        Topology cage_topology;
        const TriMesh cage_mesh = to_openmesh(cage, &cage_topology);
        expect(closed_sphere(cage_topology), std::string(name) + ": cage of " + std::to_string(cage.vertex_count()) +
                                                 " vertices is closed and manifold for OpenMesh (" + describe(cage_topology) + ")");
        expect(signed_volume6(cage_mesh) > 0, std::string(name) + ": cage faces point outward (positive volume)");
        const std::vector<uint32_t> triangles = cage.triangles();
        check_repaired_cage(name, skin, skeleton, ends);
        if (template_triangles.empty()) {
            template_triangles = triangles;
        } else {
            expect(triangles == template_triangles, std::string(name) + ": cage has the template cage's triangles");
        }
    }
}

// One OBJ object's polygons with its vertices renumbered from 0.
Polygons object_polygons(const sample_polygons& pack, const sample_object& object) {
    Polygons out;
    std::vector<long> renumbered(pack.vertex_count, -1);
    std::size_t offset = 0;
    for (std::size_t f = 0; f < object.first_face; ++f) {
        offset += pack.face_counts[f];
    }
    for (std::size_t f = object.first_face; f < object.first_face + object.face_count; ++f) {
        for (uint32_t k = 0; k < pack.face_counts[f]; ++k) {
            const uint32_t vertex = pack.face_indices[offset++];
            if (renumbered[vertex] < 0) {
                renumbered[vertex] = static_cast<long>(out.positions.size() / 3);
                out.positions.insert(out.positions.end(), pack.positions + 3 * vertex, pack.positions + 3 * vertex + 3);
            }
            out.face_indices.push_back(static_cast<uint32_t>(renumbered[vertex]));
        }
        out.face_counts.push_back(pack.face_counts[f]);
    }
    return out;
}

// OpenMesh's reader adds each face to a halfedge structure, which only holds manifold,
// consistently oriented surfaces; a face it cannot add goes onto copies of its vertices. So the
// pack is a set of closed, oriented surfaces exactly when OpenMesh adds no vertex and finds no
// boundary. Each OBJ object (read with the plain reader, which keeps the `o` names) must also
// be accepted by the C API as a closed, consistently oriented genus-0 surface.
void check_muscles(const std::string& data) {
    const std::string path = data + "/template_muscles.obj";
    char error[512];
    sample_polygons pack{};
    if (sample_read_obj(path.c_str(), &pack, error, sizeof error) != 0) {
        throw std::runtime_error(error);
    }
    const PolyMesh mesh = read_with_openmesh(path);
    const Topology topology = topology_of(mesh);
    expect(mesh.n_vertices() == pack.vertex_count && mesh.n_faces() == pack.face_count,
           "muscle pack: OpenMesh adds all " + std::to_string(pack.face_count) + " faces as they are (it holds " +
               std::to_string(mesh.n_vertices()) + " vertices, the file " + std::to_string(pack.vertex_count) + ")");
    expect(topology.boundary_halfedges == 0 && topology.non_manifold_vertices == 0 && topology.euler_characteristic == 2 * 32,
           "muscle pack: 32 closed pieces for OpenMesh (" + describe(topology) + ")");
    std::size_t accepted = 0;
    for (std::size_t i = 0; i < pack.object_count; ++i) {
        const Polygons polygons = object_polygons(pack, pack.objects[i]);
        try {
            const cagecast::Mesh muscle = cagecast::Mesh::create(polygons.positions, polygons.face_counts, polygons.face_indices);
            accepted += muscle.genus() == 0 ? 1 : 0;
        } catch (const cagecast::Error& error) {
            std::printf("     %s: %s\n", pack.objects[i].name, error.what());
        }
    }
    expect(pack.object_count == 32 && accepted == pack.object_count,
           "muscle pack: the C API accepts " + std::to_string(accepted) + " of " + std::to_string(pack.object_count) +
               " muscles as closed genus-0 surfaces");
    sample_polygons_free(&pack);
}

// ---------------------------------------------------------------- distances

using Vec3 = OpenMesh::Vec3d;

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = OpenMesh::dot(ab, ap), d2 = OpenMesh::dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) {
        return a;
    }
    const Vec3 bp = p - b;
    const double d3 = OpenMesh::dot(ab, bp), d4 = OpenMesh::dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) {
        return b;
    }
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        return a + ab * (d1 / (d1 - d3));
    }
    const Vec3 cp = p - c;
    const double d5 = OpenMesh::dot(ab, cp), d6 = OpenMesh::dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) {
        return c;
    }
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        return a + ac * (d2 / (d2 - d6));
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    const double denominator = 1 / (va + vb + vc);
    return a + ab * (vb * denominator) + ac * (vc * denominator);
}

// Mean distance from each point to the nearest of all triangles, by trying every triangle.
double brute_force_mean_distance(const std::vector<double>& points, const std::vector<double>& positions, const std::vector<uint32_t>& triangles) {
    const auto vertex = [&](uint32_t i) { return Vec3(positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]); };
    double sum = 0;
    for (std::size_t i = 0; i < points.size(); i += 3) {
        const Vec3 p(points[i], points[i + 1], points[i + 2]);
        double nearest = std::numeric_limits<double>::infinity();
        for (std::size_t t = 0; t < triangles.size(); t += 3) {
            const Vec3 q = closest_point_on_triangle(p, vertex(triangles[t]), vertex(triangles[t + 1]), vertex(triangles[t + 2]));
            nearest = std::min(nearest, (p - q).sqrnorm());
        }
        sum += std::sqrt(nearest);
    }
    return sum / static_cast<double>(points.size() / 3);
}

struct LoadedCharacter {
    Polygons polygons;
    cagecast::Mesh skin;
    cagecast::Cage cage;
};

LoadedCharacter load_character(const std::string& data, const std::string& name) {
    const PolyMesh mesh = read_with_openmesh(data + "/" + name + ".obj");
    Polygons polygons = polygons_of(mesh);
    cagecast::Mesh skin = cagecast::Mesh::create(polygons.positions, polygons.face_counts, polygons.face_indices);
    const cagecast::Skeleton skeleton = read_skeleton(data + "/" + name + ".skeleton.json");
    cagecast::Cage cage = cagecast::Cage::build(skin, skeleton, skeleton.find_joints({"hand_l", "hand_r", "foot_l", "foot_r", "head"}));
    return LoadedCharacter{std::move(polygons), std::move(skin), std::move(cage)};
}

void check_distances(const std::string& data) {
    const LoadedCharacter template_character = load_character(data, "template");
    const std::size_t step = 24;
    for (const char* name : characters) {
        if (std::strcmp(name, "template") == 0) {
            continue;
        }
        const LoadedCharacter target = load_character(data, name);
        const std::vector<double> mapped = cagecast::map_points(template_character.cage, target.cage, template_character.polygons.positions);
        std::vector<double> sample;
        for (std::size_t v = 0; v < mapped.size() / 3; v += step) {
            sample.insert(sample.end(), mapped.begin() + static_cast<long>(3 * v), mapped.begin() + static_cast<long>(3 * v + 3));
        }
        const cagecast_distance_stats library = cagecast::measure_distance(sample, target.skin);
        const double brute_force = brute_force_mean_distance(sample, target.polygons.positions, target.skin.triangles());
        const double relative = std::fabs(library.mean - brute_force) / brute_force;
        char figures[160];
        std::snprintf(figures, sizeof figures, "library mean %.9g, brute force %.9g, relative difference %.2e over %zu points", library.mean,
                      brute_force, relative, sample.size() / 3);
        expect(library.count == sample.size() / 3 && relative <= 0.02, std::string("template skin mapped into ") + name + ": " + figures);
    }
}

// ---------------------------------------------------------------- broken meshes

// A small polygon mesh that the test writes in several formats.
struct Sample {
    std::vector<double> positions;
    std::vector<std::vector<uint32_t>> faces;
};

Sample tetrahedron() {
    return Sample{{1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1}, {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}}};
}

Sample open_tetrahedron() {
    Sample sample = tetrahedron();
    sample.faces.pop_back();
    return sample;
}

// Two tetrahedra glued along edge 0-1, which four faces then share.
Sample glued_tetrahedra() {
    Sample sample = tetrahedron();
    sample.positions.insert(sample.positions.end(), {3, 0, 1, 3, 1, -1});
    sample.faces.insert(sample.faces.end(), {{0, 1, 4}, {0, 5, 1}, {0, 4, 5}, {1, 5, 4}});
    return sample;
}

Sample tetrahedron_with_nan() {
    Sample sample = tetrahedron();
    sample.positions[7] = std::numeric_limits<double>::quiet_NaN();
    return sample;
}

std::string number(double value) {
    if (std::isnan(value)) {
        return "nan";
    }
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", value);
    return text;
}

void write_obj(const Sample& sample, const std::string& path) {
    std::ofstream out(path);
    for (std::size_t i = 0; i < sample.positions.size(); i += 3) {
        out << "v " << number(sample.positions[i]) << ' ' << number(sample.positions[i + 1]) << ' ' << number(sample.positions[i + 2]) << '\n';
    }
    for (const auto& face : sample.faces) {
        out << 'f';
        for (const uint32_t v : face) {
            out << ' ' << v + 1;
        }
        out << '\n';
    }
}

template <class T>
void put(std::ofstream& out, T value) {
    out.write(reinterpret_cast<const char*>(&value), sizeof value);  // little-endian machines only (checked in main)
}

// ASCII OFF, or OpenMesh's binary OFF (little-endian int32 counts and indices, float32 coordinates).
void write_off(const Sample& sample, const std::string& path, bool binary) {
    std::ofstream out(path, std::ios::binary);
    const auto vertex_count = static_cast<int32_t>(sample.positions.size() / 3);
    const auto face_count = static_cast<int32_t>(sample.faces.size());
    if (binary) {
        out << "OFF BINARY\n";
        put<int32_t>(out, vertex_count);
        put<int32_t>(out, face_count);
        put<int32_t>(out, 0);
        for (const double x : sample.positions) {
            put<float>(out, static_cast<float>(x));
        }
        for (const auto& face : sample.faces) {
            put<int32_t>(out, static_cast<int32_t>(face.size()));
            for (const uint32_t v : face) {
                put<int32_t>(out, static_cast<int32_t>(v));
            }
        }
        return;
    }
    out << "OFF\n" << vertex_count << ' ' << face_count << " 0\n";
    for (std::size_t i = 0; i < sample.positions.size(); i += 3) {
        out << number(sample.positions[i]) << ' ' << number(sample.positions[i + 1]) << ' ' << number(sample.positions[i + 2]) << '\n';
    }
    for (const auto& face : sample.faces) {
        out << face.size();
        for (const uint32_t v : face) {
            out << ' ' << v;
        }
        out << '\n';
    }
}

// ASCII PLY, or binary little-endian PLY with double coordinates.
void write_ply(const Sample& sample, const std::string& path, bool binary) {
    std::ofstream out(path, std::ios::binary);
    out << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\nelement vertex " << sample.positions.size() / 3
        << "\nproperty double x\nproperty double y\nproperty double z\nelement face " << sample.faces.size()
        << "\nproperty list uchar int vertex_indices\nend_header\n";
    for (std::size_t i = 0; i < sample.positions.size(); i += 3) {
        if (binary) {
            put<double>(out, sample.positions[i]);
            put<double>(out, sample.positions[i + 1]);
            put<double>(out, sample.positions[i + 2]);
        } else {
            out << number(sample.positions[i]) << ' ' << number(sample.positions[i + 1]) << ' ' << number(sample.positions[i + 2]) << '\n';
        }
    }
    for (const auto& face : sample.faces) {
        if (binary) {
            put<uint8_t>(out, static_cast<uint8_t>(face.size()));
            for (const uint32_t v : face) {
                put<int32_t>(out, static_cast<int32_t>(v));
            }
        } else {
            out << face.size();
            for (const uint32_t v : face) {
                out << ' ' << v;
            }
            out << '\n';
        }
    }
}

cagecast_status status_of_mesh(const Polygons& polygons) {
    try {
        cagecast::Mesh::create(polygons.positions, polygons.face_counts, polygons.face_indices);
    } catch (const cagecast::Error& error) {
        std::printf("     %s\n", error.what());
        return error.status();
    }
    return CAGECAST_OK;
}

Polygons polygons_of(const Sample& sample) {
    Polygons out{sample.positions, {}, {}};
    for (const auto& face : sample.faces) {
        out.face_counts.push_back(static_cast<uint32_t>(face.size()));
        out.face_indices.insert(out.face_indices.end(), face.begin(), face.end());
    }
    return out;
}

// One broken sample in one file format: what OpenMesh delivers, and the C API's verdict on it.
struct BrokenCase {
    const char* defect;
    Sample sample;
    const char* format;  // "obj", "off", "off-binary", "ply", "ply-binary"
    cagecast_status expected;
    // Whether OpenMesh is expected to deliver a different vertex count than written (it splits
    // non-manifold faces onto copies of their vertices, and drops a vertex it cannot parse).
    bool openmesh_changes_vertices;
};

std::string write_case(const BrokenCase& c, const std::string& work) {
    const std::string format = c.format;
    const std::string extension = format.substr(0, 3);
    const std::string path = work + "/" + c.defect + "_" + format + "." + extension;
    if (extension == "obj") {
        write_obj(c.sample, path);
    } else if (extension == "off") {
        write_off(c.sample, path, format == "off-binary");
    } else {
        write_ply(c.sample, path, format == "ply-binary");
    }
    return path;
}

void check_broken_meshes(const std::string& work) {
    // OpenMesh cannot hold an edge with four faces: its reader moves the faces it cannot add
    // onto copies of their vertices, so the C API sees an open surface. The file's own faces,
    // passed straight to the C API, are refused as non-manifold (checked below). A "nan" in
    // ASCII files stops OpenMesh's number parsing, so NaN reaches the C API only through the
    // binary OFF and PLY readers; from OBJ the vertex is dropped and the rest is open.
    const std::vector<BrokenCase> cases = {
        {"open", open_tetrahedron(), "obj", CAGECAST_OPEN_SURFACE, false},
        {"open", open_tetrahedron(), "off", CAGECAST_OPEN_SURFACE, false},
        {"open", open_tetrahedron(), "ply", CAGECAST_OPEN_SURFACE, false},
        {"non_manifold", glued_tetrahedra(), "obj", CAGECAST_OPEN_SURFACE, true},
        {"non_manifold", glued_tetrahedra(), "off", CAGECAST_OPEN_SURFACE, true},
        {"non_manifold", glued_tetrahedra(), "ply", CAGECAST_OPEN_SURFACE, true},
        {"nan", tetrahedron_with_nan(), "obj", CAGECAST_OPEN_SURFACE, true},
        {"nan", tetrahedron_with_nan(), "off-binary", CAGECAST_NON_FINITE_VERTEX, false},
        {"nan", tetrahedron_with_nan(), "ply-binary", CAGECAST_NON_FINITE_VERTEX, false},
        {"closed", tetrahedron(), "obj", CAGECAST_OK, false},
        {"closed", tetrahedron(), "off-binary", CAGECAST_OK, false},
        {"closed", tetrahedron(), "ply-binary", CAGECAST_OK, false},
    };
    for (const BrokenCase& c : cases) {
        const std::string path = write_case(c, work);
        const PolyMesh mesh = read_with_openmesh(path);
        const bool vertices_changed = mesh.n_vertices() != c.sample.positions.size() / 3;
        const cagecast_status status = status_of_mesh(polygons_of(mesh));
        expect(status == c.expected && vertices_changed == c.openmesh_changes_vertices,
               std::string(c.defect) + " as " + c.format + " read by OpenMesh (" + std::to_string(mesh.n_vertices()) + " vertices, " +
                   std::to_string(mesh.n_faces()) + " faces): " + cagecast_status_name(status) + ", expected " +
                   cagecast_status_name(c.expected));
    }
    expect(status_of_mesh(polygons_of(glued_tetrahedra())) == CAGECAST_NON_MANIFOLD_EDGE,
           "non_manifold as written: CAGECAST_NON_MANIFOLD_EDGE");
    expect(status_of_mesh(polygons_of(tetrahedron_with_nan())) == CAGECAST_NON_FINITE_VERTEX, "nan as written: CAGECAST_NON_FINITE_VERTEX");
}

bool little_endian() {
    const uint16_t one = 1;
    unsigned char first = 0;
    std::memcpy(&first, &one, 1);
    return first == 1;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: %s characters|muscles|distances DATA_DIR | broken WORK_DIR\n", argv[0]);
        return 2;
    }
    const std::string command = argv[1];
    try {
        if (command == "characters") {
            check_characters(argv[2]);
        } else if (command == "muscles") {
            check_muscles(argv[2]);
        } else if (command == "distances") {
            check_distances(argv[2]);
        } else if (command == "broken" && little_endian()) {
            check_broken_meshes(argv[2]);
        } else {
            std::fprintf(stderr, "unknown command %s (or a big-endian machine for 'broken')\n", argv[1]);
            return 2;
        }
    } catch (const std::exception& error) {
        std::fprintf(stderr, "FAIL %s\n", error.what());
        return 1;
    }
    return checks::summary();
}
