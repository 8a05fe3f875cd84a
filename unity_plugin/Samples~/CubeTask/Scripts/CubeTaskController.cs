// steadyhand sample — the cube task scene (docs/cube-task.md): draws a simple hand and the cube
// the task shows. The task itself (targets, touch test, flex acquisition, times, Table 1) is
// the library's (Steadyhand.CubeTask over sh_cube_task_*): this controller feeds it the hand
// pose every frame and every FLEX_BEGIN event, renders its state (the cube's centre, edge and
// role; the hand green while the index is flexed; the prompt), and asks it to write the
// results CSV and Table 1 when it is done.
// Colours: each primitive keeps the material Unity gives it (the render pipeline's default:
// Standard in the built-in pipeline, Lit in URP/HDRP) and only its main colour is set
// (Material.color is the shader's [MainColor] property, _Color or _BaseColor). A shader looked
// up by name would be magenta in a pipeline it was not written for.
// SPDX-License-Identifier: MIT
// UnityEngine code: compiled by Unity only (see the package README's limits).
using System.Collections.Generic;
using System.IO;
using UnityEngine;
// The namespace of this sample is also called CubeTask: name the library's class by an alias.
using NativeCubeTask = Steadyhand.CubeTask;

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

        private NativeCubeTask _task;
        private GameObject _cube;
        private Material _cubeMaterial;
        private uint _acquisitions;
        private readonly Transform[] _joints = new Transform[Drawn.Length];
        private Material _handMaterial;
        private readonly List<Material> _materials = new List<Material>();  // copies made here
        private bool _saved;

        /// <summary>The task (null until Start).</summary>
        public NativeCubeTask Task
        {
            get { return _task; }
        }

        /// <summary>What to tell the participant now.</summary>
        public string Prompt { get; private set; }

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
            _cube = GameObject.CreatePrimitive(PrimitiveType.Cube);
            _cube.name = "cube";
            _cube.transform.SetParent(tracker.transform, false);
            _cubeMaterial = Colored(_cube.GetComponent<Renderer>(), Color.blue);
            Destroy(_cube.GetComponent<Collider>());
            _cube.SetActive(false);
            // Positions in the tracker's convention (Unity's), as the poses.
            _task = new NativeCubeTask(trials, hand, tracker.Tracker != null ? tracker.Tracker.Convention : Convention.Unity,
                                 subject, cubeSizeM, cubeDistanceM);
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
            if (_task != null)
                _task.Dispose();
            _task = null;
            foreach (var m in _materials)
                if (m != null)
                    Destroy(m);
            _materials.Clear();
        }

        private void Update()
        {
            var t = tracker != null ? tracker.Tracker : null;
            HandPose hp;
            if (_task == null || t == null || !t.TryGetHandPose(hand, out hp))
                return;
            for (int i = 0; i < Drawn.Length; ++i)
            {
                var p = hp.GetSegment(Drawn[i]);
                _joints[i].localPosition = new Vector3(p.PositionM.X, p.PositionM.Y, p.PositionM.Z);
                _joints[i].localRotation = new Quaternion(p.Orientation.X, p.Orientation.Y, p.Orientation.Z, p.Orientation.W);
            }
            _task.Update(hp);  // before this frame's events (DefaultExecutionOrder above)
            Render();
        }

        private void OnFlexBegin(Hand h, float flexionRad)
        {
            if (_task == null)
                return;
            _task.HandleEvent(tracker.CurrentEvent);  // the task keeps its own hand's only
            Render();
        }

        private void Render()
        {
            CubeTaskState s = _task.GetState();
            _handMaterial.color = s.IsFlexed ? Color.green : Color.white;
            _cube.SetActive(s.CubeRole != CubeRole.None);
            _cube.transform.localPosition = new Vector3(s.CubeCentreM.X, s.CubeCentreM.Y, s.CubeCentreM.Z);
            _cube.transform.localScale = Vector3.one * s.CubeEdgeM;
            _cubeMaterial.color = s.CubeRole == CubeRole.Start ? Color.blue : Color.red;
            Prompt = s.GetPrompt();
            if (s.Acquisitions != _acquisitions)
            {
                _acquisitions = s.Acquisitions;
                Debug.Log("cube task: " + Prompt);
            }
            if (s.Phase == CubePhase.Done && !_saved)
            {
                _saved = true;
                string path = Path.Combine(Application.persistentDataPath,
                                           "cube_task_" + subject + "_" + System.DateTime.Now.ToString("yyyyMMdd_HHmmss") + ".csv");
                string table = Path.ChangeExtension(path, ".table1.csv");
                _task.WriteCsv(path, table);
                Debug.Log("cube task finished: " + path + "\n" + File.ReadAllText(path) + "\n" + File.ReadAllText(table));
            }
        }
    }
}
