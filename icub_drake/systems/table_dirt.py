"""`TableDirt`: the ink on the table, wiped off where a sponge presses while it slides.

The rule (Archard-like wear: removal grows with the distance slid under pressure):

- Only contact polygons of the sponge–table surface whose pressure is at or above ``pressure_threshold``
  clean: a sponge that merely skims the table leaves a marker line. The default, 150 Pa, is half the mean
  pressure of the lightest press the controller uses (2 N over the 65 cm² face, 308 Pa), so a whole face
  pressed with 2–10 N cleans, while the edges of a tilted or lifting sponge do not.
- Under such a polygon the ink of each cell decays as ``exp(-λ d)`` with ``d`` the distance that polygon
  slid on the table since the last update, and λ set so that one passage of the sponge's 5 cm depth
  removes ``fraction_per_passage`` (default 0.6: a real eraser leaves a trace after one swipe).

It updates at ``update_period`` (default 0.01 s, 100 Hz: a Python system costs ~0.3 ms a call).
"""

from __future__ import annotations

import cv2
import numpy as np
from pydrake.common.value import Value
from pydrake.math import RigidTransform
from pydrake.multibody.plant import ContactResults
from pydrake.systems.framework import BasicVector, LeafSystem

from icub_drake.dirt.ink import InkGrid

PASSAGE_LENGTH = 0.05  # m: the sponge's depth along x, what one passage over a cell slides


class TableDirt(LeafSystem):
    """Holds the ink grid as discrete state and wipes it from hydroelastic contact results.

    .. pydrake_system::

        name: TableDirt
        input_ports:
        - contact_results
        - body_poses
        output_ports:
        - ink
        - ink_removed_fraction

    ``ink``: (ny · nx,) the ink amounts in [0, 1], row-major over the grid of `InkGrid` (reshape to
    ``grid_shape``). ``ink_removed_fraction``: (1,) 1 − ink / initial ink (0 when there was no ink).
    State: the ink, the initial total, each sponge's pose at the last update (to measure sliding).
    `sponge_bodies`: the sponge body, or a list of them (one per working arm).
    """

    def __init__(self, plant, sponge_bodies, table_body, grid: InkGrid | None = None,
                 pressure_threshold: float = 150.0, fraction_per_passage: float = 0.6, update_period: float = 0.01):
        super().__init__()
        if not 0.0 < fraction_per_passage < 1.0:
            raise ValueError(f"fraction_per_passage = {fraction_per_passage}; expected a fraction in (0, 1)")
        if pressure_threshold < 0:
            raise ValueError(f"pressure_threshold = {pressure_threshold} Pa; expected ≥ 0")
        grid = InkGrid.empty() if grid is None else grid
        self.grid_template = InkGrid(np.zeros_like(grid.amount), grid.x0, grid.y0, grid.cell)
        self.grid_shape = grid.amount.shape
        self.pressure_threshold = pressure_threshold
        self.decay_per_metre = -np.log(1.0 - fraction_per_passage) / PASSAGE_LENGTH
        sponges = list(sponge_bodies) if isinstance(sponge_bodies, (list, tuple)) else [sponge_bodies]
        self._sponge_geometries = [set(plant.GetCollisionGeometriesForBody(body)) for body in sponges]
        self._table_geometries = set(plant.GetCollisionGeometriesForBody(table_body))
        self._sponge_indices = [int(body.index()) for body in sponges]

        self._ink = self.DeclareDiscreteState(grid.amount.ravel().astype(float))
        self._initial = self.DeclareDiscreteState(np.array([grid.total()]))
        # Per sponge: R (9), p (3), valid (1).
        self._last_pose = self.DeclareDiscreteState(np.tile(np.r_[np.eye(3).ravel(), np.zeros(3), 0.0], len(sponges)))
        self._contacts = self.DeclareAbstractInputPort("contact_results", Value(ContactResults()))
        self._poses = self.DeclareAbstractInputPort("body_poses", Value([RigidTransform()]))
        self.DeclareStateOutputPort("ink", self._ink)
        self.DeclareVectorOutputPort("ink_removed_fraction", BasicVector(1), self._calc_fraction)
        self.DeclarePeriodicDiscreteUpdateEvent(update_period, 0.0, self._update)

    # -- state helpers -------------------------------------------------------------------------
    def set_ink(self, context, grid: InkGrid) -> None:
        """Put `grid`'s ink on the table in `context` (its initial ink for the removed fraction)."""
        if grid.amount.shape != self.grid_shape:
            raise ValueError(f"ink grid has shape {grid.amount.shape}; expected {self.grid_shape}")
        context.SetDiscreteState(self._ink, grid.amount.ravel().astype(float))
        context.SetDiscreteState(self._initial, [grid.total()])

    def ink_grid(self, context) -> InkGrid:
        """The current ink as an InkGrid (a copy)."""
        amount = context.get_discrete_state(self._ink).get_value().reshape(self.grid_shape).astype(np.float32)
        t = self.grid_template
        return InkGrid(amount, t.x0, t.y0, t.cell)

    def _calc_fraction(self, context, output):
        initial = context.get_discrete_state(self._initial).get_value()[0]
        now = context.get_discrete_state(self._ink).get_value().sum()
        output.SetAtIndex(0, 0.0 if initial <= 0 else 1.0 - now / initial)

    # -- the wiping rule -----------------------------------------------------------------------
    def _sponge_surfaces(self, results: ContactResults, sponge_geometries: set):
        for i in range(results.num_hydroelastic_contacts()):
            surface = results.hydroelastic_contact_info(i).contact_surface()
            pair = {surface.id_M(), surface.id_N()}
            if pair & sponge_geometries and pair & self._table_geometries:
                yield surface

    def _update(self, context, discrete_state):
        poses = self._poses.Eval(context)
        last = context.get_discrete_state(self._last_pose).get_value().reshape(-1, 13)
        now = np.array([np.r_[poses[k].rotation().matrix().ravel(), poses[k].translation(), 1.0] for k in self._sponge_indices])
        discrete_state.get_mutable_vector(self._last_pose).SetFromVector(now.ravel())
        factor = None
        for k, geometries in enumerate(self._sponge_geometries):
            if last[k, 12] == 0.0:
                continue  # first update: nothing to compare the pose with yet
            surfaces = list(self._sponge_surfaces(self._contacts.Eval(context), geometries))
            if not surfaces:
                continue
            factor = np.ones(self.grid_shape) if factor is None else factor
            X_WS = poses[self._sponge_indices[k]]
            X_WS_last = RigidTransform(_rotation(last[k, :9]), last[k, 9:12])
            X_SW = X_WS.inverse()
            for surface in surfaces:
                self._apply(surface, X_SW, X_WS_last, self.grid_template, factor)
        if factor is not None:
            ink = context.get_discrete_state(self._ink).get_value().reshape(self.grid_shape)
            discrete_state.get_mutable_vector(self._ink).SetFromVector((ink * factor).ravel())

    def _apply(self, surface, X_SW, X_WS_last, grid: InkGrid, factor: np.ndarray) -> None:
        """Multiply `factor` by each pressed polygon's decay, over the cells the polygon covers."""
        if surface.is_triangle():
            mesh, field = surface.tri_mesh_W(), surface.tri_e_MN()
        else:
            mesh, field = surface.poly_mesh_W(), surface.poly_e_MN()
        n = mesh.num_elements()
        centroids = np.array([mesh.element_centroid(e) for e in range(n)])
        pressed = np.array([field.EvaluateCartesian(e, centroids[e]) >= self.pressure_threshold for e in range(n)])
        if not pressed.any():
            return
        # How far each bit of the face slid since the last update, following the sponge's motion
        # (rigid: p_now − X_WS_last·X_SW·p_now), all polygons at once.
        X = (X_WS_last.multiply(X_SW)).GetAsMatrix4()
        slid = np.linalg.norm((centroids - (centroids @ X[:3, :3].T + X[:3, 3]))[:, :2], axis=1)
        shift = 4
        vertices = np.array([mesh.vertex(i)[:2] for i in range(mesh.num_vertices())])
        fixed = np.round(grid.to_grid(vertices) * (1 << shift)).astype(np.int32)
        labels = np.zeros(self.grid_shape, np.int32)
        decay = [1.0]
        for e in np.flatnonzero(pressed & (slid > 0.0)):
            element = mesh.element(int(e))
            pts = fixed[[element.vertex(k) for k in range(element.num_vertices())]]
            decay.append(float(np.exp(-self.decay_per_metre * slid[e])))
            cv2.fillPoly(labels, [pts.reshape(-1, 1, 2)], color=len(decay) - 1, lineType=cv2.LINE_8, shift=shift)
        if len(decay) > 1:
            factor *= np.asarray(decay)[labels]


def _rotation(flat: np.ndarray):
    from pydrake.math import RotationMatrix

    return RotationMatrix(np.asarray(flat).reshape(3, 3))
