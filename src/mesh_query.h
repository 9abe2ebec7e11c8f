// Point queries on a SimplexMesh<D>: closest point and distance through a bounding-volume
// hierarchy, and the generalized winding number, exact and with a hierarchical far field.
#pragma once
#include "simplex_mesh.h"

#include <limits>
#include <vector>

namespace aq {

// Built once from a mesh (copied, so the query outlives it); every query is const and thread-safe.
//
// The hierarchy is a binary tree of axis-aligned boxes over the faces (median split of the face
// centroids along the box's longest axis, up to k_leaf faces a leaf). The closest-point query
// visits the nearer child first and skips every box farther than the best distance so far.
//
// The generalized winding number (Jacobson, Kavan and Sorkine-Hornung 2013) is the solid angle
// (3D) or angle (2D) the faces subtend at x, over 4 pi (2 pi): 1 inside a closed, outward mesh,
// 0 outside, and about 1 inside a mesh with holes, so "inside where w > 1/2" survives a scan's
// gaps where ray parity does not. The fast variant (Barill et al. 2018) replaces a tree node
// seen from farther than beta times its radius by the Taylor expansion of the kernel about the
// node's area-weighted centroid, to the third derivative (their "order 2": the node's summed
// area normal and its first and second moments, each face's integrated exactly), which costs
// O(log n) a point instead of O(n).
template <int D> class MeshQuery {
public:
    // beta: a node is expanded when seen from beyond beta times its radius; the default keeps the
    // expansion within 1e-3 of the exact sum (worst of 10^4 points, tests/test_mesh_query.cpp): the
    // error falls as beta^-3 in 2D and beta^-4 in 3D.
    static constexpr Real k_beta = D == 2 ? 4.0 : 3.0;
    explicit MeshQuery(const SimplexMesh<D>& mesh, Real beta = k_beta);

    struct Closest {
        Real distance = std::numeric_limits<Real>::infinity();
        Vec<D> point = Vec<D>::Zero();
        Index face = -1;  // -1: nothing within max_distance (or no faces)
    };
    // The nearest point of the mesh to x, if any lies within max_distance.
    Closest closest(const Vec<D>& x, Real max_distance = std::numeric_limits<Real>::infinity()) const;
    Real winding_number(const Vec<D>& x) const;        // hierarchical (Barill et al. 2018)
    Real winding_number_exact(const Vec<D>& x) const;  // the sum over every face

    const SimplexMesh<D>& mesh() const { return mesh_; }
    Vec<D> box_min() const { return nodes_.empty() ? Vec<D>::Zero() : nodes_.front().lo; }
    Vec<D> box_max() const { return nodes_.empty() ? Vec<D>::Zero() : nodes_.front().hi; }

private:
    static constexpr int k_leaf = 4;
    struct Node {
        Vec<D> lo, hi;          // bounding box of the node's faces
        Vec<D> centre;          // area-weighted centroid of its faces
        Vec<D> normal;          // sum of the faces' area normals (the dipole)
        Eigen::Matrix<Real, D, D> moment;  // sum of area_normal (centroid - centre)^T (the quadrupole)
        std::array<Eigen::Matrix<Real, D, D>, D> second;  // [i]: sum of n_i * integral of (y - c)(y - c)^T
        Real radius = 0;        // farthest vertex of its faces from `centre`
        int first = 0, count = 0;  // its faces: order_[first, first + count)
        int child = -1;         // left child; the right one is child + 1; -1 for a leaf
    };
    void build(int slot, int first, int count, std::vector<Vec<D>>& centroids);
    Real face_winding(Index f, const Vec<D>& x) const;
    Vec<D> closest_on_face(Index f, const Vec<D>& x) const;

    SimplexMesh<D> mesh_;
    Real beta_;
    std::vector<int> order_;  // face indices, each node's faces contiguous
    std::vector<Node> nodes_;
};

}  // namespace aq
