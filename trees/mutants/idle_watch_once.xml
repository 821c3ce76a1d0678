<?xml version="1.0" encoding="UTF-8"?>
<!--
  MUTANT (trees/mutants/MUTANTS.toml): WatchForFace checks once (the paper's bare condition, with DetectFace's failure_count 2 so that the timeout still ends the search) instead of every tick: a face that appears a moment after the robot woke up is not looked at again.
-->
<root BTCPP_format="4" main_tree_to_execute="Idle">

  <!--
    "the robot tries to detect a face (ShapesFaceConditional node), but if none is
    detected after a specific time (Delay decorator node) ..."
    Keeps looking, one check per tick, until a face is seen; the caller's Parallel ends
    the search (a timeout in the idle tree, the last POI in the look-for-user tree).
    The paper's bare condition is checked once only: a Parallel never re-ticks a child
    that has completed (BT.CPP 4.8.2 src/controls/parallel_node.cpp), so a face that
    appears one tick later is never seen.
  -->
  <BehaviorTree ID="WatchForFace">
    <ShapesFaceConditional name="FaceDetected"/>
  </BehaviorTree>

  <!--
    "ShapesFaceIdentifConditional: checks the topic /facerecognised, of type Boolean, and
    outputs a String that is stored as username, name of the identified person, in the
    Blackboard of the tree"
    "No face is recognised after 5 seconds, in such case the robot displays the SHAPES
    login page"
    Tries every tick (for the same reason as WatchForFace) for at most 5 s: SUCCESS with
    `username` set, or FAILURE after 5 s; the caller then shows its page. In the paper
    the login page is the Delay's child, inside the Parallel: the timer keeps running
    while the recognised branch goes on (saying the reminder), and can fire in the
    middle of it, showing the login page over the reminder and halting the speech.
  -->
  <BehaviorTree ID="RecogniseFace">
    <Parallel name="RecogniseWithin5s" success_count="1" failure_count="1">
      <RetryUntilSuccessful name="KeepTryingToRecognise" num_attempts="-1">
        <ShapesFaceIdentifConditional name="FaceRecognised" username="{username}"/>
      </RetryUntilSuccessful>
      <Delay name="RecognitionTimeout" delay_msec="5000">
        <AlwaysFailure name="NotRecognisedInTime"/>
      </Delay>
    </Parallel>
  </BehaviorTree>

  <!--
    "For this the InteractionStatusConditional Decorator node is checked continuously
    until it returns FAILURE, that is, no face, speech or touch-screen action is
    detected."
    KeepRunningUntilFailure checks the condition every tick and fails when it fails;
    ForceSuccess turns that normal end into SUCCESS, so that the look-for-user tree goes
    on to dock and the idle tree's Repeat starts its next cycle ("The behaviour then ends
    by going back to sleep and starting from the beginning").
  -->
  <BehaviorTree ID="WaitForInteractionEnd">
    <ForceSuccess name="InteractionEnded">
      <KeepRunningUntilFailure name="WhileInteracting">
        <InteractionStatusConditional name="StillInteracting"/>
      </KeepRunningUntilFailure>
    </ForceSuccess>
  </BehaviorTree>


  <BehaviorTree ID="Idle">
    <!--
      "it will be constantly repeating the tree using a Repeat node, as the goal is to
      have long-term interaction where the robot starts from a "sleeping" position,
      interacts when a user comes, and goes back to "sleeping" position when done."
    -->
    <Repeat name="IdleForever" num_cycles="-1">
      <!--
        "the Sequence will return FAILURE, and the tree would start again thanks to the
        RetryUntilSuccessful, by putting the robot to sleep."
      -->
      <RetryUntilSuccessful name="StartAgainAsleep" num_attempts="-1">
        <Sequence name="IdleCycle">
          <!--
            "a TTSACTION Control Action node that triggers robot Text-To-Speech with
            movements. The type of robot motion to do is indicated in tags
            <mark name='doTrick trickName=sleep' />."
          -->
          <TTSAction name="GoToSleep" text="&lt;mark name='doTrick trickName=sleep' /&gt;"/>
          <!--
            "the conditional node InteractionStatusConditional waits to detect any human
            interaction": a face, a touch of the screen, or speech. Until then the
            Sequence fails and StartAgainAsleep starts the cycle over (the robot stays
            asleep).
          -->
          <InteractionStatusConditional name="InteractionDetected"/>
          <!--
            "will tick the next node that makes ARI raise the head and look around."
            The paper does not name the trick; look_around is our choice.
          -->
          <TTSAction name="WakeUp" text="&lt;mark name='doTrick trickName=look_around' /&gt;"/>
          <!--
            "As in the Parallel a failure threshold of 2 has been defined [...] thanks to
            the success threshold of 1, the tree will continue ticking the next node."
            With WatchForFace retrying, the left branch never fails, so the threshold that
            lets the timeout end the search is 1 (2 would wait for a face forever).
            The paper gives no value for "a specific time"; we use 5 s.
          -->
          <Parallel name="DetectFace" success_count="1" failure_count="2">
            <SubTree ID="WatchForFace"/>
            <Delay name="FaceTimeout" delay_msec="5000">
              <AlwaysFailure name="NoFaceInTime"/>
            </Delay>
          </Parallel>
          <!--
            "The Parallel node in this case offers two options to return a SUCCESS: Face
            is recognised [...] the robot displays the SHAPES Apps Menu [...] No face is
            recognised after 5 seconds, in such case the robot displays the SHAPES login
            page so the user can authenticate using username and password login using the
            same GoToWebAction node."
            RecogniseFace gives the recogniser 5 s; the page comes after it.
          -->
          <Fallback name="IdentifyFace">
            <Sequence name="GreetRecognisedUser">
              <SubTree ID="RecogniseFace" name="RecogniseUser" username="{username}"/>
              <GoToWebAction name="ShowAppsMenu" url="http://localhost/shapes/apps"/>
            </Sequence>
            <GoToWebAction name="ShowLoginPage" url="http://localhost/shapes/login"/>
          </Fallback>
          <!-- "The behaviour then ends by going back to sleep and starting from the beginning." -->
          <SubTree ID="WaitForInteractionEnd"/>
        </Sequence>
      </RetryUntilSuccessful>
    </Repeat>
  </BehaviorTree>

  <TreeNodesModel>
    <Action ID="TTSAction">
      <input_port name="text" type="std::string">text to say (ROS action /tts); &lt;mark name='doTrick trickName=...' /&gt; tags select a motion</input_port>
    </Action>
    <Condition ID="InteractionStatusConditional"/>
    <Condition ID="ShapesFaceConditional"/>
    <Condition ID="ShapesFaceIdentifConditional">
      <output_port name="username" type="std::string">name of the recognised person (topic /facerecognised)</output_port>
    </Condition>
    <Action ID="GoToWebAction">
      <input_port name="url" type="std::string">web page to show on the touch screen (published on /web/goto)</input_port>
    </Action>
    <SubTree ID="WatchForFace"/>
    <SubTree ID="RecogniseFace">
      <output_port name="username" type="std::string">name of the recognised person</output_port>
    </SubTree>
    <SubTree ID="WaitForInteractionEnd"/>
  </TreeNodesModel>
</root>
