// steadyhand sample — the cube task scene (docs/cube-task.md): builds the cubes and a simple
// hand, feeds CubeTaskLogic with the knuckle position every frame and with every FLEX_BEGIN
// event (its timestamp), colours the hand green while the index is flexed, and writes the
// results CSV and Table 1 when the task is finished.
// Colours: each primitive keeps the material Unity gives it (the render pipeline's default:
// Standard in the built-in pipeline, Lit in URP/HDRP) and only its main colour is set
// (Material.color is the shader's [MainColor] property, _Color or _BaseColor). A shader looked
// up by name would be magenta in a pipeline it was not written for.
// SPDX-License-Identifier: MIT
// UnityEngine code: compiled by Unity only (see the package README's limits).
using System.Collections.Generic;
using System.IO;
using UnityEngine;

namespace Steadyhand.Samples.CubeTask
{
    [AddComponentMenu("Steadyhand/Samples/Cube Task Controller")]
    [DefaultExecutionOrder(-2000)]  // read the pose before the tracker dispatches this frame's events
    public sealed class CubeTaskController : MonoBehaviour
    {
        [SerializeField] private SteadyhandTracker tracker;
        [SerializeField] private Hand hand = Hand.Right;
        [SerializeField] private string subject = "S01";
        [SerializeField] private int trials = 3;
        [SerializeField] private float cubeDistanceM = 0.25f;
        [SerializeField] private float cubeSizeM = 0.10f;
        private static readonly Segment[] Drawn =
        {
            Segment.Palm, Segment.Wrist, Segment.ThumbProximal, Segment.ThumbDistal, Segment.ThumbTip,
            Segment.IndexProximal, Segment.IndexIntermediate, Segment.IndexDistal, Segment.IndexTip,
            Segment.MiddleProximal, Segment.MiddleIntermediate, Segment.MiddleDistal, Segment.MiddleTip,
            Segment.RingProximal, Segment.RingIntermediate, Segment.RingDistal, Segment.RingTip,
            Segment.LittleProximal, Segment.LittleIntermediate, Segment.LittleDistal, Segment.LittleTip,
        };

        private CubeTaskLogic _logic;
        private GameObject _start;
        private readonly GameObject[] _cubes = new GameObject[5];
        private readonly Transform[] _joints = new Transform[Drawn.Length];
        private Material _handMaterial;
        private readonly List<Material> _materials = new List<Material>();  // copies made here
        private bool _saved;

        public CubeTaskLogic Logic
        {
            get { return _logic; }
        }

        private void Start()
        {
            if (tracker == null)
                tracker = SteadyhandTracker.FindInScene();
            tracker.onFlexBegin.AddListener(OnFlexBegin);
            for (int i = 0; i < Drawn.Length; ++i)
            {
                var go = GameObject.CreatePrimitive(PrimitiveType.Sphere);
                go.name = "joint " + Library.SegmentName(Drawn[i]);
                go.transform.SetParent(tracker.transform, false);
                go.transform.localScale = Vector3.one * (Drawn[i] == Segment.Palm ? 0.05f : 0.018f);
                var r = go.GetComponent<Renderer>();
                if (_handMaterial == null)
                {
                    // One copy of the first sphere's own material, shared by all the joints so
                    // that one colour change recolours the hand.
                    _handMaterial = Colored(r, Color.white);
                }
                r.sharedMaterial = _handMaterial;
                Destroy(go.GetComponent<Collider>());
                _joints[i] = go.transform;
            }
        }

        private GameObject MakeCube(string name, Vec3 p, Color color)
        {
            var go = GameObject.CreatePrimitive(PrimitiveType.Cube);
            go.name = name;
            go.transform.SetParent(tracker.transform, false);
            go.transform.localPosition = new Vector3(p.X, p.Y, p.Z);
            go.transform.localScale = Vector3.one * cubeSizeM;
            Colored(go.GetComponent<Renderer>(), color);
            Destroy(go.GetComponent<Collider>());
            return go;
        }

        // Renderer.material makes this renderer its own copy of its material; copies are not
        // destroyed with the objects, so they are kept to be destroyed in OnDestroy.
        private Material Colored(Renderer r, Color color)
        {
            Material m = r.material;
            m.color = color;
            _materials.Add(m);
            return m;
        }

        private void OnDestroy()
        {
            if (tracker != null)
                tracker.onFlexBegin.RemoveListener(OnFlexBegin);
            foreach (var m in _materials)
                if (m != null)
                    Destroy(m);
            _materials.Clear();
        }

        private void Update()
        {
            var t = tracker != null ? tracker.Tracker : null;
            HandPose hp;
            if (t == null || !t.TryGetHandPose(hand, out hp))
                return;
            for (int i = 0; i < Drawn.Length; ++i)
            {
                var p = hp.GetSegment(Drawn[i]);
                _joints[i].localPosition = new Vector3(p.PositionM.X, p.PositionM.Y, p.PositionM.Z);
                _joints[i].localRotation = new Quaternion(p.Orientation.X, p.Orientation.Y, p.Orientation.Z, p.Orientation.W);
            }
            _handMaterial.color = hp.IsIndexFlexed ? Color.green : Color.white;

            var knuckle = hp.GetSegment(Segment.IndexProximal);
            if (_logic == null)
            {
                if (!knuckle.IsPositionValid)
                    return;
                // The origin: the touch point in the first valid pose (docs/cube-task.md).
                _logic = new CubeTaskLogic(knuckle.PositionM)
                {
                    Trials = trials,
                    CubeDistanceM = cubeDistanceM,
                    CubeSizeM = cubeSizeM,
                };
                _start = MakeCube("start cube", _logic.Origin, Color.blue);
                for (int i = 0; i < _cubes.Length; ++i)
                {
                    _cubes[i] = MakeCube(CubeTaskLogic.CubeNames[i] + " cube", _logic.CubeCenter(i), Color.red);
                    _cubes[i].SetActive(false);
                }
            }
            _logic.OnPose(knuckle.PositionM);
            ShowCubes();
            if (_logic.Phase == CubeTaskPhase.Finished && !_saved)
            {
                _saved = true;
                string path = Path.Combine(Application.persistentDataPath,
                                           "cube_task_" + subject + "_" + System.DateTime.Now.ToString("yyyyMMdd_HHmmss") + ".csv");
                File.WriteAllText(path, _logic.ResultsCsv(subject));
                File.WriteAllText(Path.ChangeExtension(path, ".table1.csv"), _logic.TableCsv());
                Debug.Log("cube task finished: " + path + "\n" + _logic.ResultsCsv(subject) + "\n" + _logic.TableCsv());
            }
        }

        private void OnFlexBegin(Hand h, float flexionRad)
        {
            if (_logic == null || h != hand)
                return;
            double t = tracker.CurrentEvent.TimestampNs * 1e-9;
            int acquired = _logic.OnFlexBegin(t);
            if (acquired >= 0)
                Debug.Log(string.Format("cube task: {0} cube in {1:F3} s", CubeTaskLogic.CubeNames[acquired],
                                        _logic.LastCubeTimeS));
            ShowCubes();
        }

        private void ShowCubes()
        {
            _start.SetActive(_logic.Phase == CubeTaskPhase.WaitingForStart);
            for (int i = 0; i < _cubes.Length; ++i)
                _cubes[i].SetActive(_logic.CurrentCube == i);
        }
    }
}
